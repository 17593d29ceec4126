//! `sweep.csv`: one row per point, keyed by the point's parameter values.
//!
//! Columns: the swept keys (the values exactly as given to the config), `status` (`ok` or
//! `failed`), `reason`, then every field of the steady [`CycleMetrics`] (a failed row carries
//! its last closed cycle, if any, for information). Floats are written in Rust's shortest
//! round-trip form, so parsing a cell gives back the computed value bit for bit.

use ornithopter_msgs::CycleMetrics;

use super::point::PointResult;

pub use super::columns::METRICS;

fn metric_cells(c: &CycleMetrics) -> [String; 13] {
    [
        c.cycle.to_string(),
        c.t_start_s.to_string(),
        c.t_end_s.to_string(),
        c.frequency_hz.to_string(),
        c.mean_fx_n.to_string(),
        c.mean_fz_n.to_string(),
        c.mean_my_nm.to_string(),
        c.p_flap_w.to_string(),
        c.p_useful_w.to_string(),
        c.efficiency.to_string(),
        c.p_elec_w.to_string(),
        c.drivetrain_efficiency.to_string(),
        c.energy_audit_residual.to_string(),
    ]
}

/// The header fields for the swept `keys`.
pub fn header(keys: &[String]) -> Vec<String> {
    keys.iter()
        .cloned()
        .chain(["status".to_string(), "reason".to_string()])
        .chain(METRICS.iter().map(|m| m.to_string()))
        .collect()
}

/// The fields of one row.
pub fn row(values: &[&str], result: &PointResult) -> Vec<String> {
    let mut out: Vec<String> = values.iter().map(|v| v.to_string()).collect();
    out.push(result.status.as_str().to_string());
    // One line per row: newlines in a reason become spaces.
    out.push(result.reason.replace(['\n', '\r'], " "));
    match &result.metrics {
        Some(c) => out.extend(metric_cells(c)),
        None => out.extend(std::iter::repeat_n(String::new(), METRICS.len())),
    }
    out
}

/// One CSV line (with its newline); fields with `,`, `"` or newlines are quoted (RFC 4180).
pub fn line(fields: &[String]) -> String {
    let mut s = String::new();
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        if f.contains([',', '"', '\n', '\r']) {
            s.push('"');
            s.push_str(&f.replace('"', "\"\""));
            s.push('"');
        } else {
            s.push_str(f);
        }
    }
    s.push('\n');
    s
}

/// Splits one CSV line into fields; `None` if a quote is left open.
pub fn split(line: &str) -> Option<Vec<String>> {
    let mut fields = Vec::new();
    let mut cur = String::new();
    let mut chars = line.trim_end_matches(['\n', '\r']).chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        if quoted {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    cur.push('"');
                    chars.next();
                } else {
                    quoted = false;
                }
            } else {
                cur.push(c);
            }
        } else if c == '"' {
            quoted = true;
        } else if c == ',' {
            fields.push(std::mem::take(&mut cur));
        } else {
            cur.push(c);
        }
    }
    if quoted {
        return None;
    }
    fields.push(cur);
    Some(fields)
}

/// Why a `sweep.csv` cannot be resumed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The first line does not split into CSV fields.
    #[error("the header line is not valid CSV")]
    HeaderNotCsv,
    /// The header is shorter than the sweep's metric columns.
    #[error("the header does not have the sweep columns")]
    HeaderTooShort,
    /// The header's columns are not those of a sweep over its keys.
    #[error("the header is not that of a sweep (expected `{expected}`)")]
    NotASweep {
        /// The header a sweep over the same keys writes.
        expected: String,
    },
}

/// A parsed `sweep.csv`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// The swept keys (the first columns).
    pub keys: Vec<String>,
    /// Every complete row's fields, in file order.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Parses a file's text. Lines with the wrong number of fields (a row cut short by an
    /// interrupted sweep) are dropped. An unexpected header is an error.
    pub fn parse(text: &str) -> Result<Table, TableError> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let Some(first) = lines.next() else {
            return Ok(Table::default());
        };
        let head = split(first).ok_or(TableError::HeaderNotCsv)?;
        let n_meta = 2 + METRICS.len();
        if head.len() < n_meta + 1 {
            return Err(TableError::HeaderTooShort);
        }
        let keys = head[..head.len() - n_meta].to_vec();
        if header(&keys) != head {
            return Err(TableError::NotASweep {
                expected: header(&keys).join(","),
            });
        }
        let rows = lines
            .filter_map(split)
            .filter(|f| f.len() == head.len())
            .collect();
        Ok(Table { keys, rows })
    }

    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        header(&self.keys).iter().position(|h| h == name)
    }

    /// The row whose key cells equal `values`.
    pub fn find(&self, values: &[&str]) -> Option<&Vec<String>> {
        self.rows.iter().find(|r| {
            r.len() >= values.len() && r.iter().zip(values).all(|(a, b)| a.as_str() == *b)
        })
    }

    /// The whole file: header and rows.
    pub fn to_text(&self) -> String {
        let mut s = line(&header(&self.keys));
        for r in &self.rows {
            s.push_str(&line(r));
        }
        s
    }
}

/// A row's status is `ok` and its metric `name` parses as a finite number.
pub fn ok_metric(table: &Table, row: &[String], name: &str) -> Option<f64> {
    let status = table.column("status")?;
    if row.get(status).map(String::as_str) != Some("ok") {
        return None;
    }
    let v: f64 = row.get(table.column(name)?)?.parse().ok()?;
    v.is_finite().then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::point::Status;

    /// Writing then parsing is the identity, with a reason holding commas and quotes.
    #[test]
    fn round_trip() {
        let keys = vec!["kinematics.frequency_hz".to_string()];
        let failed = PointResult {
            status: Status::Failed,
            reason: "blow-up at t = 1, state \"x\"".into(),
            metrics: None,
        };
        let ok = PointResult {
            status: Status::Ok,
            reason: String::new(),
            metrics: Some(CycleMetrics {
                mean_fx_n: 0.1 + 0.2,
                ..CycleMetrics::default()
            }),
        };
        let t = Table {
            keys: keys.clone(),
            rows: vec![row(&["2"], &failed), row(&["2.6"], &ok)],
        };
        let back = Table::parse(&t.to_text()).unwrap();
        assert_eq!(back, t);
        let fx = ok_metric(&back, &back.rows[1], "mean_fx_n").unwrap();
        assert_eq!(fx.to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(ok_metric(&back, &back.rows[0], "mean_fx_n"), None);
        assert_eq!(back.find(&["2.6"]), Some(&back.rows[1]));
    }

    /// A row cut short (interrupted write) is dropped, the others kept.
    #[test]
    fn drops_truncated_rows() {
        let keys = vec!["a".to_string()];
        let ok = PointResult {
            status: Status::Ok,
            reason: String::new(),
            metrics: Some(CycleMetrics::default()),
        };
        let mut text = Table {
            keys,
            rows: vec![row(&["1"], &ok)],
        }
        .to_text();
        text.push_str("2,ok,,0,0.1");
        let back = Table::parse(&text).unwrap();
        assert_eq!(back.rows.len(), 1);
    }
}
