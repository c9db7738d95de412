//! Float64 values in a scene: a number (broadcast to every element) or an
//! array of exactly as many numbers as the variable has, all finite.

use super::Validator;
use toml::Spanned;

/// A TOML number as f64 (integers too).
fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl Validator<'_> {
    /// A Float64 value of `len` elements for variable `var`, or None
    /// (reported at `key`).
    pub(super) fn floats(
        &mut self,
        value: &Spanned<toml::Value>,
        len: usize,
        key: &str,
        var: &str,
    ) -> Option<Vec<f64>> {
        let vals = match value.get_ref() {
            toml::Value::Array(a) => {
                if a.len() != len {
                    self.err(
                        value.span(),
                        key,
                        format!(
                            "array shape mismatch: '{var}' has {len} values, the scene gives {}",
                            a.len()
                        ),
                    );
                    return None;
                }
                let mut out = Vec::with_capacity(a.len());
                for x in a {
                    let Some(f) = number(x) else {
                        self.err(
                            value.span(),
                            key,
                            format!(
                                "type mismatch: '{var}' is Float64, the array holds {}",
                                x.type_str()
                            ),
                        );
                        return None;
                    };
                    out.push(f);
                }
                out
            }
            v => match number(v) {
                Some(f) => vec![f; len],
                None => {
                    self.err(
                        value.span(),
                        key,
                        format!("type mismatch: '{var}' is Float64, got {}", v.type_str()),
                    );
                    return None;
                }
            },
        };
        if let Some(bad) = vals.iter().find(|x| !x.is_finite()) {
            self.err(
                value.span(),
                key,
                format!("'{var}' must be finite, got {bad}"),
            );
            return None;
        }
        Some(vals)
    }
}
