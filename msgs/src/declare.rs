//! How the one declaration of each message (the `messages!` table in `messages.rs`) expands
//! into everything the suite needs of it.
//!
//! The declaration lists the fields of a message once, in wire order, with their docs and
//! types. Each module that needs something of every message calls `messages!` with one of
//! the generators below, so nothing is written twice:
//!
//! | generator | module | what it derives |
//! |---|---|---|
//! | `bond_structs` | [`crate::bonds`] | the plain struct the node code uses (`stamp_ns` first for a stamped bond) |
//! | `pack_impls` | [`crate::window`] | [`Pack`](crate::window::Pack): the values of one step in a bond window |
//! | `ros_mirrors` | [`crate::ros::msg`] | the ROS mirror (`header` first) and its [`RosMessage`](crate::ros::RosMessage) field list |
//! | `ros_conversions` | `ros::convert` | bond ↔ mirror (`stamp_ns` ↔ `header.stamp`, every other field copied) |
//! | `ros_list` | [`crate::ros`] | [`ORNITHOPTER_MSGS`](crate::ros::ORNITHOPTER_MSGS), every mirrored type |
//!
//! An entry is one of
//!
//! - `bond Name { fields }`: a stamped bond carried by a standard ROS message (the DDS
//!   shell maps it, `nodes/ros/src/convert.rs`) and in bond windows;
//! - `bond Name, msg RosName, frame(FRAME) { fields }`: a stamped bond with its own
//!   `ornithopter_msgs` interface `RosName`, the header in frame `FRAME`;
//! - `unstamped Name, msg RosName { fields }`: a bond without a stamp (the message gets
//!   the stamp of the step it is published at);
//! - `msg RosName { fields }`: a lock-step message that exists only on the wire.
//!
//! Field types are `f64`, `[f64; N]` (N a literal), `[f64]` (a sequence, `Vec<f64>`),
//! `u32`, `u64`, `bool` and `String`; `msg_type!` names their `.msg` types.

/// The Rust type of a declared field type (`[f64]` is the sequence `Vec<f64>`).
macro_rules! field_ty {
    ([f64]) => { Vec<f64> };
    ([f64; $n:literal]) => { [f64; $n] };
    ($t:ident) => { $t };
}

/// The `.msg` type of a declared field type.
macro_rules! msg_type {
    (f64) => {
        "float64"
    };
    ([f64; $n:literal]) => {
        concat!("float64[", $n, "]")
    };
    ([f64]) => {
        "float64[]"
    };
    (u32) => {
        "uint32"
    };
    (u64) => {
        "uint64"
    };
    (bool) => {
        "bool"
    };
    (String) => {
        "string"
    };
}

/// Values a field takes in a bond window.
macro_rules! pack_width {
    (f64) => {
        1
    };
    ([f64; $n:literal]) => {
        $n
    };
}

/// Appends a field's values to a bond window.
macro_rules! pack_put {
    ($out:ident, $e:expr, f64) => {
        $out.push($e)
    };
    ($out:ident, $e:expr, [f64; $n:literal]) => {
        $out.extend_from_slice(&$e)
    };
}

/// Reads a field's values from a bond window at the cursor `$at`, advancing it.
macro_rules! pack_get {
    ($v:ident, $at:ident, f64) => {{
        let x = $v[$at];
        $at += 1;
        x
    }};
    ($v:ident, $at:ident, [f64; $n:literal]) => {{
        let mut a = [0.0; $n];
        a.copy_from_slice(&$v[$at..$at + $n]);
        $at += $n;
        a
    }};
}

/// The plain structs of the bonds (`msg`-only entries have none).
macro_rules! bond_structs {
    () => {};
    (
        $(#[$m:meta])*
        bond $b:ident $(, msg $r:ident, frame($fr:expr))?
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
        pub struct $b {
            /// Step time, ns.
            pub stamp_ns: i64,
            $($(#[$fm])* pub $f: field_ty!($t),)*
        }
        bond_structs!($($rest)*);
    };
    (
        $(#[$m:meta])*
        unstamped $b:ident, msg $r:ident
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
        pub struct $b {
            $($(#[$fm])* pub $f: field_ty!($t),)*
        }
        bond_structs!($($rest)*);
    };
    ($(#[$m:meta])* msg $r:ident { $($body:tt)* } $($rest:tt)*) => {
        bond_structs!($($rest)*);
    };
}

/// [`Pack`](crate::window::Pack) of every stamped bond: its fields in order, arrays element
/// by element, the stamp left out (a window's steps are stamped by their index).
macro_rules! pack_impls {
    () => {};
    (
        $(#[$m:meta])*
        bond $b:ident $(, msg $r:ident, frame($fr:expr))?
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        impl $crate::window::Pack for $crate::bonds::$b {
            const WIDTH: usize = 0 $(+ pack_width!($t))*;
            fn pack(&self, out: &mut Vec<f64>) {
                $(pack_put!(out, self.$f, $t);)*
            }
            // The cursor's last advance is not read: the width check covers it.
            #[allow(unused_assignments)]
            fn unpack(values: &[f64], stamp_ns: i64) -> Self {
                let mut at = 0;
                Self {
                    stamp_ns,
                    $($f: pack_get!(values, at, $t),)*
                }
            }
        }
        pack_impls!($($rest)*);
    };
    ($(#[$m:meta])* unstamped $b:ident, msg $r:ident { $($body:tt)* } $($rest:tt)*) => {
        pack_impls!($($rest)*);
    };
    ($(#[$m:meta])* msg $r:ident { $($body:tt)* } $($rest:tt)*) => {
        pack_impls!($($rest)*);
    };
}

/// One ROS mirror: `header`, then the fields; and its [`RosMessage`](crate::ros::RosMessage).
macro_rules! ros_mirror {
    ($(#[$m:meta])* $r:ident { $($(#[$fm:meta])* $f:ident: $t:tt),* }) => {
        $(#[$m])*
        #[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
        pub struct $r {
            /// Sim time of the step the message belongs to, and the frame of its data.
            pub header: $crate::ros::std_msgs::Header,
            $($(#[$fm])* pub $f: field_ty!($t),)*
        }
        impl $crate::ros::RosMessage for $r {
            const TYPE_NAME: &'static str = concat!("ornithopter_msgs/msg/", stringify!($r));
            const DDS_TYPE_NAME: &'static str =
                concat!("ornithopter_msgs::msg::dds_::", stringify!($r), "_");
            const FIELDS: &'static [(&'static str, &'static str)] = &[
                ("header", "std_msgs/Header"),
                $((stringify!($f), msg_type!($t)),)*
            ];
        }
    };
}

/// The `ornithopter_msgs` mirrors: of every bond with a `msg`, and of every `msg` entry.
macro_rules! ros_mirrors {
    () => {};
    (
        $(#[$m:meta])*
        bond $b:ident { $($body:tt)* }
        $($rest:tt)*
    ) => {
        ros_mirrors!($($rest)*);
    };
    (
        $(#[$m:meta])*
        bond $b:ident, msg $r:ident, frame($fr:expr)
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        ros_mirror!(
            #[doc = concat!("`", stringify!($r), ".msg`: the wire form of [`", stringify!($b),
                "`](crate::bonds::", stringify!($b), "), its `stamp_ns` in `header.stamp`.")]
            $r { $($(#[$fm])* $f: $t),* }
        );
        ros_mirrors!($($rest)*);
    };
    (
        $(#[$m:meta])*
        unstamped $b:ident, msg $r:ident
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        ros_mirror!(
            #[doc = concat!("`", stringify!($r), ".msg`: the wire form of [`", stringify!($b),
                "`](crate::bonds::", stringify!($b), "), stamped with the step it is published at.")]
            $r { $($(#[$fm])* $f: $t),* }
        );
        ros_mirrors!($($rest)*);
    };
    (
        $(#[$m:meta])*
        msg $r:ident
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        ros_mirror!($(#[$m])* $r { $($(#[$fm])* $f: $t),* });
        ros_mirrors!($($rest)*);
    };
}

/// Bond ↔ mirror: the bond's `stamp_ns` becomes `header.stamp` (sec/nanosec, exact), every
/// other field is copied unchanged, so a bond survives the round trip bit for bit.
macro_rules! ros_conversions {
    () => {};
    ($(#[$m:meta])* bond $b:ident { $($body:tt)* } $($rest:tt)*) => {
        ros_conversions!($($rest)*);
    };
    (
        $(#[$m:meta])*
        bond $b:ident, msg $r:ident, frame($fr:expr)
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        impl From<$crate::bonds::$b> for $crate::ros::msg::$r {
            fn from(b: $crate::bonds::$b) -> Self {
                Self {
                    header: $crate::ros::std_msgs::Header::stamped(b.stamp_ns, $fr),
                    $($f: b.$f,)*
                }
            }
        }
        impl From<&$crate::ros::msg::$r> for $crate::bonds::$b {
            fn from(m: &$crate::ros::msg::$r) -> Self {
                Self {
                    stamp_ns: m.header.stamp_ns(),
                    $($f: m.$f,)*
                }
            }
        }
        impl From<$crate::ros::msg::$r> for $crate::bonds::$b {
            fn from(m: $crate::ros::msg::$r) -> Self {
                Self::from(&m)
            }
        }
        ros_conversions!($($rest)*);
    };
    (
        $(#[$m:meta])*
        unstamped $b:ident, msg $r:ident
        { $($(#[$fm:meta])* $f:ident: $t:tt),* $(,)? }
        $($rest:tt)*
    ) => {
        impl $crate::ros::msg::$r {
            #[doc = concat!("The message of `b`, stamped `stamp_ns` (the step it is published \
                at: [`", stringify!($b), "`](crate::bonds::", stringify!($b),
                ") carries no stamp of its own).")]
            pub fn from_bond(stamp_ns: i64, b: &$crate::bonds::$b) -> Self {
                Self {
                    header: $crate::ros::std_msgs::Header::stamped(stamp_ns, ""),
                    $($f: b.$f,)*
                }
            }
        }
        /// The bond's fields (the header's stamp is dropped).
        impl From<&$crate::ros::msg::$r> for $crate::bonds::$b {
            fn from(m: &$crate::ros::msg::$r) -> Self {
                Self {
                    $($f: m.$f,)*
                }
            }
        }
        ros_conversions!($($rest)*);
    };
    ($(#[$m:meta])* msg $r:ident { $($body:tt)* } $($rest:tt)*) => {
        ros_conversions!($($rest)*);
    };
}

/// `ORNITHOPTER_MSGS`: `(TYPE_NAME, FIELDS)` of every mirror, in declaration order.
macro_rules! ros_list {
    (@list [$($r:ident)*]) => {
        /// The `ornithopter_msgs` types: `(TYPE_NAME, FIELDS)` of each, for checks and tools.
        pub const ORNITHOPTER_MSGS: &[(&str, &[(&str, &str)])] = &[$(
            (
                <$crate::ros::msg::$r as $crate::ros::RosMessage>::TYPE_NAME,
                <$crate::ros::msg::$r as $crate::ros::RosMessage>::FIELDS,
            ),
        )*];
    };
    (@list [$($r:ident)*] $(#[$m:meta])* bond $b:ident { $($body:tt)* } $($rest:tt)*) => {
        ros_list!(@list [$($r)*] $($rest)*);
    };
    (
        @list [$($r:ident)*]
        $(#[$m:meta])* bond $b:ident, msg $new:ident, frame($fr:expr) { $($body:tt)* }
        $($rest:tt)*
    ) => {
        ros_list!(@list [$($r)* $new] $($rest)*);
    };
    (
        @list [$($r:ident)*]
        $(#[$m:meta])* unstamped $b:ident, msg $new:ident { $($body:tt)* }
        $($rest:tt)*
    ) => {
        ros_list!(@list [$($r)* $new] $($rest)*);
    };
    (@list [$($r:ident)*] $(#[$m:meta])* msg $new:ident { $($body:tt)* } $($rest:tt)*) => {
        ros_list!(@list [$($r)* $new] $($rest)*);
    };
    ($($all:tt)*) => {
        ros_list!(@list [] $($all)*);
    };
}
