//! Parsing `"unit.variable"`, `"unit.variable[i]"` and `"unit.variable:max"`.

/// A reduction of an array to one CSV column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    Min,
    Max,
    Mean,
    Sum,
}

impl Reduction {
    /// Applies the reduction.
    pub fn apply(self, values: &[f64]) -> f64 {
        match self {
            Reduction::Min => values.iter().copied().fold(f64::INFINITY, f64::min),
            Reduction::Max => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Reduction::Sum => values.iter().sum(),
            Reduction::Mean => values.iter().sum::<f64>() / values.len().max(1) as f64,
        }
    }
}

/// What part of a variable is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selector {
    Whole,
    Element(usize),
    Reduce(Reduction),
}

/// A parsed reference.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParsedRef<'a> {
    pub unit: &'a str,
    pub variable: &'a str,
    pub selector: Selector,
}

/// Parses a reference; the error says what form is expected.
pub fn parse(text: &str) -> Result<ParsedRef<'_>, String> {
    let Some((unit, rest)) = text.split_once('.') else {
        return Err(format!("'{text}' is not of the form \"unit.variable\""));
    };
    if unit.is_empty() {
        return Err(format!("'{text}' has an empty unit name"));
    }
    let (variable, selector) = if let Some((v, red)) = rest.split_once(':') {
        let r = match red {
            "min" => Reduction::Min,
            "max" => Reduction::Max,
            "mean" => Reduction::Mean,
            "sum" => Reduction::Sum,
            _ => {
                return Err(format!(
                    "unknown reduction ':{red}' in '{text}' (use :min, :max, :mean or :sum)"
                ))
            }
        };
        (v, Selector::Reduce(r))
    } else if let Some(open) = rest.find('[') {
        let Some(inner) = rest[open + 1..].strip_suffix(']') else {
            return Err(format!("'{text}': an index is written [i] at the end"));
        };
        let i: usize = inner
            .trim()
            .parse()
            .map_err(|_| format!("'{text}': index '{inner}' is not a non-negative integer"))?;
        (&rest[..open], Selector::Element(i))
    } else {
        (rest, Selector::Whole)
    };
    if variable.is_empty() {
        return Err(format!("'{text}' has an empty variable name"));
    }
    Ok(ParsedRef {
        unit,
        variable,
        selector,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        assert_eq!(
            parse("a.b").unwrap(),
            ParsedRef {
                unit: "a",
                variable: "b",
                selector: Selector::Whole
            }
        );
        assert_eq!(parse("a.b[3]").unwrap().selector, Selector::Element(3));
        assert_eq!(
            parse("a.b:max").unwrap().selector,
            Selector::Reduce(Reduction::Max)
        );
        assert!(matches!(parse("ab"), Err(e) if e.to_string().contains("is not of the form")));
        assert!(matches!(parse(".b"), Err(e) if e.to_string().contains("has an empty unit name")));
        assert!(matches!(
            parse("a."),
            Err(e) if e.to_string().contains("has an empty variable name")
        ));
        assert!(matches!(
            parse("a.b[x]"),
            Err(e) if e.to_string().contains("index 'x' is not a non-negative integer")
        ));
        assert!(matches!(
            parse("a.b[1"),
            Err(e) if e.to_string().contains("an index is written [i] at the end")
        ));
        assert!(matches!(
            parse("a.b:median"),
            Err(e) if e.to_string().contains("unknown reduction ':median'")
        ));
    }

    #[test]
    fn reductions() {
        let v = [1.0, -2.0, 4.0];
        assert_eq!(Reduction::Min.apply(&v), -2.0);
        assert_eq!(Reduction::Max.apply(&v), 4.0);
        assert_eq!(Reduction::Sum.apply(&v), 3.0);
        assert_eq!(Reduction::Mean.apply(&v), 1.0);
    }
}
