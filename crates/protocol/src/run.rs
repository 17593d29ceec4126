//! Run ids: their text form, and the tag of the status and fault lines.

/// The environment variable that gives a participant its run id (16 hex digits; the
/// launcher sets it for every node it starts).
pub const RUN_ID_VAR: &str = "ORNITHOPTER_RUN_ID";

/// A run id from its text: 1 to 16 hex digits, not 0 (0 marks a participant that was not
/// told its run).
pub fn parse_run_id(text: &str) -> Result<u64, String> {
    match u64::from_str_radix(text.trim(), 16) {
        Ok(id) if id != 0 && text.trim().len() <= 16 => Ok(id),
        _ => Err(format!(
            "{RUN_ID_VAR}=`{text}`: expected 1 to 16 hex digits, not all zero"
        )),
    }
}

/// `text` tagged with run `run_id` (the form of `/sim/status` and `/sim/fault` lines).
pub fn tag_run(text: &str, run_id: u64) -> String {
    format!("{text} [run {run_id:016x}]")
}

/// The run of a line tagged by [`tag_run`] and the line without the tag (`None`: untagged).
pub fn split_run(text: &str) -> (Option<u64>, &str) {
    let Some(open) = text.rfind(" [run ") else {
        return (None, text);
    };
    let tag = &text[open + 6..];
    match tag
        .strip_suffix(']')
        .and_then(|hex| u64::from_str_radix(hex, 16).ok())
    {
        Some(id) => (Some(id), &text[..open]),
        None => (None, text),
    }
}
