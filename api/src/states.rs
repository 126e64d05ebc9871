//! The states and phases of studies, designs and jobs, as the coordinator stores
//! them (SQLite text columns) and sends them (JSON strings).
//!
//! Each name is the snake_case spelling of its variant, the same in the database,
//! on the wire and in [`std::fmt::Display`]; [`std::str::FromStr`] (and `TryFrom<String>`, which
//! the coordinator's row decoding uses) refuses any other text with an
//! [`UnknownName`] error. The state and phase types order by name, as
//! `ORDER BY state` sorts the stored text. `JobKind` and `DesignPhase` get the same
//! names (`DesignPhase` lives in [`crate::design`], `JobKind` in [`crate::jobs`]).

use serde::{Deserialize, Serialize};

/// Text that names no variant of a state or phase type.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} {name:?}")]
pub struct UnknownName {
    /// What was being named (`study state`, `job state`, ...).
    pub kind: &'static str,
    /// The text that names none of its variants.
    pub name: String,
}

/// `as_str`, `ALL`, `Display`, `FromStr` and `TryFrom<String>` for a fieldless
/// enum whose serde names are the given strings.
macro_rules! names {
    ($ty:ident, $kind:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every variant, in declaration order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The name stored and sent for this variant.
            pub const fn as_str(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = $crate::states::UnknownName;

            fn from_str(s: &str) -> Result<Self, $crate::states::UnknownName> {
                match s {
                    $($name => Ok($ty::$variant),)+
                    _ => Err($crate::states::UnknownName {
                        kind: $kind,
                        name: s.to_string(),
                    }),
                }
            }
        }

        impl TryFrom<String> for $ty {
            type Error = $crate::states::UnknownName;

            fn try_from(s: String) -> Result<Self, $crate::states::UnknownName> {
                s.parse()
            }
        }
    };
}

/// `Ord` by name (as SQL sorts the stored text), for a type with `as_str`.
macro_rules! order_by_name {
    ($ty:ident) => {
        impl PartialOrd for $ty {
            fn partial_cmp(&self, other: &Self) -> Option<::std::cmp::Ordering> {
                Some(self.cmp(other))
            }
        }

        impl Ord for $ty {
            /// By name (as SQL sorts the stored text).
            fn cmp(&self, other: &Self) -> ::std::cmp::Ordering {
                self.as_str().cmp(other.as_str())
            }
        }
    };
}

pub(crate) use {names, order_by_name};

/// Where a study is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum StudyState {
    /// The optimizer (or sweep driver) is still proposing or waiting for designs.
    Running,
    /// Ended normally (see the study's `finish_reason`).
    Finished,
    /// Ended by an error (see the study's `error`).
    Failed,
    /// Ended by a user's cancel request.
    Cancelled,
}

order_by_name!(StudyState);
names!(StudyState, "study state", {
    Running => "running",
    Finished => "finished",
    Failed => "failed",
    Cancelled => "cancelled",
});

impl StudyState {
    /// Whether the study will change no more.
    pub fn is_over(self) -> bool {
        self != StudyState::Running
    }
}

/// What a study is doing, from the phase of its latest design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum StudyPhase {
    /// Evaluating the starting set (given, generated or repaired).
    StartingSet,
    /// Main optimization iterations.
    Main,
    /// Restoration iterations (minimizing n̈(2 s)).
    Restoration,
    /// A sweep study evaluating its designs.
    Sweep,
    /// The study has ended.
    Done,
}

order_by_name!(StudyPhase);
names!(StudyPhase, "study phase", {
    StartingSet => "starting_set",
    Main => "main",
    Restoration => "restoration",
    Sweep => "sweep",
    Done => "done",
});

/// Where a design's analysis stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum DesignState {
    /// Waiting for or under analysis.
    Pending,
    /// Its evaluation is stored.
    Evaluated,
    /// Its analysis failed (the optimizer treats it as infeasible).
    Failed,
    /// Its study ended before it was settled.
    Cancelled,
}

order_by_name!(DesignState);
names!(DesignState, "design state", {
    Pending => "pending",
    Evaluated => "evaluated",
    Failed => "failed",
    Cancelled => "cancelled",
});

impl DesignState {
    /// Whether the design is settled for the optimizer (evaluated or failed).
    pub fn is_settled(self) -> bool {
        matches!(self, DesignState::Evaluated | DesignState::Failed)
    }
}

/// Where a job stands. The database stores `waiting`, `ready`, `done`, `failed`
/// and `cancelled`; leases live in the coordinator's memory, which shows a leased
/// job as `leased`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum JobState {
    /// Some of its parents are not done yet.
    Waiting,
    /// In its queue, waiting for a worker.
    Ready,
    /// Leased to a worker.
    Leased,
    /// Its output is stored.
    Done,
    /// Failed for good (and so its design).
    Failed,
    /// Its design failed or its study ended first.
    Cancelled,
}

order_by_name!(JobState);
names!(JobState, "job state", {
    Waiting => "waiting",
    Ready => "ready",
    Leased => "leased",
    Done => "done",
    Failed => "failed",
    Cancelled => "cancelled",
});

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DesignPhase;
    use std::fmt;
    use std::str::FromStr;

    fn agrees<T>(all: &[T])
    where
        T: Copy + fmt::Display + FromStr<Err = UnknownName> + Serialize + PartialEq + fmt::Debug,
    {
        for &v in all {
            let json = serde_json::to_value(v).unwrap();
            assert_eq!(json, serde_json::Value::String(v.to_string()), "{v:?}");
            assert_eq!(v.to_string().parse::<T>().unwrap(), v);
        }
    }

    #[test]
    fn names_are_the_serde_names() {
        agrees(StudyState::ALL);
        agrees(StudyPhase::ALL);
        agrees(DesignState::ALL);
        agrees(DesignPhase::ALL);
        agrees(JobState::ALL);
        agrees(crate::JobKind::ALL);
    }

    #[test]
    fn unknown_names_are_refused() {
        let e = "ended".parse::<StudyState>().unwrap_err();
        assert_eq!(e.to_string(), "unknown study state \"ended\"");
        assert!(JobState::try_from("Ready".to_string()).is_err());
    }

    #[test]
    fn order_is_by_name() {
        let mut v = JobState::ALL.to_vec();
        v.sort();
        let names: Vec<&str> = v.iter().map(|s| s.as_str()).collect();
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, sorted);
    }
}
