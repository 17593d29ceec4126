//! What the machine did while a bench ran: the whole machine's CPU time counters
//! (`/proc/stat`), so that a bench can say whether its "idle machine" condition held, and the
//! CPU's name (real-time factors compare only on one machine).

/// The whole machine's CPU time since boot, in clock ticks (the `cpu` line of `/proc/stat`,
/// summed over the cores).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MachineTicks {
    /// user + nice + system + irq + softirq (guest time is inside user).
    pub busy: u64,
    /// idle + iowait.
    pub idle: u64,
    /// Time the hypervisor ran something else while this machine's cores wanted to run.
    pub steal: u64,
}

impl MachineTicks {
    /// From the text of `/proc/stat`; `None` without a well-formed `cpu` line.
    pub fn parse(stat: &str) -> Option<Self> {
        let line = stat.lines().find(|l| l.starts_with("cpu "))?;
        let v: Vec<u64> = line
            .split_whitespace()
            .skip(1)
            .map(str::parse)
            .collect::<Result<_, _>>()
            .ok()?;
        // user nice system idle iowait irq softirq steal [guest guest_nice]
        let field = |i: usize| v.get(i).copied();
        Some(Self {
            busy: field(0)? + field(1)? + field(2)? + field(5)? + field(6)?,
            idle: field(3)? + field(4)?,
            steal: field(7)?,
        })
    }

    /// This machine's counters now (`None` where `/proc/stat` cannot be read).
    pub fn read() -> Option<Self> {
        Self::parse(&std::fs::read_to_string("/proc/stat").ok()?)
    }
}

/// The machine's load between two readings, as fractions of all its cores' time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Busy (every process, the bench's own thread included).
    pub busy: f64,
    /// Stolen by the hypervisor.
    pub steal: f64,
}

impl Load {
    /// Between `before` and `after`; `None` if no tick passed.
    pub fn between(before: &MachineTicks, after: &MachineTicks) -> Option<Self> {
        let busy = after.busy.checked_sub(before.busy)? as f64;
        let idle = after.idle.checked_sub(before.idle)? as f64;
        let steal = after.steal.checked_sub(before.steal)? as f64;
        let total = busy + idle + steal;
        (total > 0.0).then(|| Self {
            busy: busy / total,
            steal: steal / total,
        })
    }
}

/// The CPU's model name (`/proc/cpuinfo`), or "unknown CPU".
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".to_string())
}
