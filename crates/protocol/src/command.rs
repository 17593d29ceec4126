//! User commands of the sim clock (`/sim/command`).

/// A user command on `/sim/command`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimCommand {
    /// Stop granting new steps (the already granted ones still run).
    Pause,
    /// Run on (at the configured pace).
    Resume,
    /// While paused: grant `n` more steps.
    Step(u64),
    /// End the run at the slowest participant's current step.
    Stop,
}

impl SimCommand {
    /// Parses `pause`, `resume`, `step`, `step N`, `stop` (surrounding blanks ignored).
    pub fn parse(text: &str) -> Result<Self, String> {
        let words: Vec<&str> = text.split_whitespace().collect();
        match words.as_slice() {
            ["pause"] => Ok(Self::Pause),
            ["resume"] => Ok(Self::Resume),
            ["stop"] => Ok(Self::Stop),
            ["step"] => Ok(Self::Step(1)),
            ["step", n] => match n.parse::<u64>() {
                Ok(n) if n > 0 => Ok(Self::Step(n)),
                _ => Err(format!("`step {n}`: N must be a positive integer")),
            },
            _ => Err(format!(
                "unknown sim command `{text}` (pause, resume, step, step N, stop)"
            )),
        }
    }
}
