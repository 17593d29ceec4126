//! The suite's nodes, listed once: the node binaries ([`Binary`]), the node instances that
//! step the physics or observe it ([`Role::ALL`]), and the processes `suite_launcher`
//! starts ([`processes`]: every role, then the sim clock). The node binaries, the
//! in-process suite, the launcher and the sim clock's default participants all read it.

use ornithopter_msgs::Side;

use crate::args::NodeIdentity;

/// A node binary of the suite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binary {
    /// `motor_node` (namespace `/left` or `/right`).
    Motor,
    /// `wing_node` (namespace `/left` or `/right`).
    Wing,
    /// `body_node`.
    Body,
    /// `aggregator_node`.
    Aggregator,
    /// `sim_clock_node`.
    SimClock,
}

impl Binary {
    /// The executable's name, e.g. `motor_node`.
    pub fn program(self) -> &'static str {
        match self {
            Binary::Motor => "motor_node",
            Binary::Wing => "wing_node",
            Binary::Body => "body_node",
            Binary::Aggregator => "aggregator_node",
            Binary::SimClock => "sim_clock_node",
        }
    }

    /// The node's name unless remapped (`-r __node:=`): the program without `_node`.
    pub fn node_name(self) -> &'static str {
        let program = self.program();
        program.strip_suffix("_node").unwrap_or(program)
    }

    /// Whether it runs once per side, in the namespace `/left` or `/right`.
    pub fn sided(self) -> bool {
        matches!(self, Binary::Motor | Binary::Wing)
    }

    /// The sections of the parameter file this binary's node reads (its physics and the
    /// lock-step schedule): what `ros2 param list` shows for it, besides `use_sim_time`.
    pub fn parameter_sections(self) -> &'static [&'static str] {
        match self {
            Binary::Motor => &["sim", "kinematics", "drive", "motor", "linkage", "wing"],
            Binary::Wing => &["sim", "flight", "kinematics", "wing", "aero"],
            Binary::Body => &["sim", "flight", "body", "tail"],
            Binary::Aggregator => &["sim", "motor"],
            Binary::SimClock => &["sim"],
        }
    }
}

/// A node of the suite that steps the physics or observes it (every node but the clock).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// `/{side}/motor`.
    Motor(Side),
    /// `/{side}/wing`.
    Wing(Side),
    /// `/body`.
    Body,
    /// `/aggregator`.
    Aggregator,
}

impl Role {
    /// Every physics/observer node of the suite, in start order.
    pub const ALL: [Role; 6] = [
        Role::Motor(Side::Left),
        Role::Motor(Side::Right),
        Role::Wing(Side::Left),
        Role::Wing(Side::Right),
        Role::Body,
        Role::Aggregator,
    ];

    /// The role binary `bin` plays on `side` (`None` for the sim clock, or for a sided
    /// binary without a side).
    pub fn of(bin: Binary, side: Option<Side>) -> Option<Role> {
        match (bin, side) {
            (Binary::Motor, Some(s)) => Some(Role::Motor(s)),
            (Binary::Wing, Some(s)) => Some(Role::Wing(s)),
            (Binary::Body, _) => Some(Role::Body),
            (Binary::Aggregator, _) => Some(Role::Aggregator),
            _ => None,
        }
    }

    /// Its binary.
    pub fn binary(self) -> Binary {
        match self {
            Role::Motor(_) => Binary::Motor,
            Role::Wing(_) => Binary::Wing,
            Role::Body => Binary::Body,
            Role::Aggregator => Binary::Aggregator,
        }
    }

    /// Its side, for the sided nodes.
    pub fn side(self) -> Option<Side> {
        match self {
            Role::Motor(s) | Role::Wing(s) => Some(s),
            Role::Body | Role::Aggregator => None,
        }
    }

    /// Default identity: namespace `/{side}` or `/`, the binary's node name.
    pub fn identity(self) -> NodeIdentity {
        NodeIdentity {
            namespace: namespace(self.side()),
            name: self.binary().node_name().to_string(),
        }
    }

    /// Fully qualified default name, e.g. `/left/motor`.
    pub fn fqn(self) -> String {
        self.identity().fqn()
    }
}

/// The namespace of a node on `side`: `/{side}`, or `/` for the unsided nodes.
pub fn namespace(side: Option<Side>) -> String {
    match side {
        Some(s) => format!("/{}", s.name()),
        None => "/".to_string(),
    }
}

/// `(binary, side)` of every process `suite_launcher` starts: every role in start order,
/// the sim clock last.
pub fn processes() -> Vec<(Binary, Option<Side>)> {
    Role::ALL
        .iter()
        .map(|r| (r.binary(), r.side()))
        .chain([(Binary::SimClock, None)])
        .collect()
}

/// Fully qualified default names of every role (the sim clock's default participants).
pub fn participants() -> Vec<String> {
    Role::ALL.iter().map(|r| r.fqn()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The roster names what the contract names: six roles under their fully qualified
    /// names, and seven processes with the clock last (named as the clock's topics name
    /// it); every role's binary maps back to it.
    #[test]
    fn roster_names_the_contract_nodes() {
        assert_eq!(
            participants(),
            [
                "/left/motor",
                "/right/motor",
                "/left/wing",
                "/right/wing",
                "/body",
                "/aggregator"
            ]
        );
        let procs = processes();
        assert_eq!(procs.len(), 7);
        assert_eq!(procs[6], (Binary::SimClock, None));
        assert_eq!(Binary::SimClock.node_name(), "sim_clock");
        assert_eq!(
            format!("/{}", Binary::SimClock.node_name()),
            crate::topics::node::SIM_CLOCK
        );
        for r in Role::ALL {
            assert_eq!(Role::of(r.binary(), r.side()), Some(r));
            assert_eq!(r.binary().sided(), r.side().is_some());
        }
        assert_eq!(Role::of(Binary::SimClock, None), None);
        assert_eq!(Role::of(Binary::Wing, None), None);
    }
}
