//! Message texts from the one catalogue, web/src/lib/catalogue/en.json (embedded by build.rs).
//!
//! Each [`crate::Error`] and [`crate::Warning`] has a `code()` and `details()`, a short list of
//! named figures; its `Display` looks `error.<code>` or `warning.<code>` up and fills the
//! template's placeholders from the details: `{name}`, and the plural form
//! `{name, plural, one {# point} other {# points}}` with `#` the number. Point and bar indices
//! are shown 1-based, frames as `A` or `B`, floats to 3 significant digits.
//!
//! ```
//! use procrustes::{Error, Frame};
//! let e = Error::Coincident { frame: Frame::B, point: 3 };
//! assert_eq!(e.code(), "coincident");
//! assert!(e.to_string().contains("point 4 in frame B"));
//! ```

use core::fmt;

include!(concat!(env!("OUT_DIR"), "/catalogue.rs"));

/// One figure of an error or warning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A 0-based position (a point or a bar), shown 1-based.
    Index(usize),
    /// A count or a limit.
    Count(usize),
    /// A measured or given number.
    Float(f64),
    /// A fixed text: a frame (`A`, `B`), an axis (`x`, `y`, `z`), or what failed.
    Text(&'static str),
}

/// The named figures of an error or warning, in the order they appear in its text.
pub type Details = Vec<(&'static str, Value)>;

/// The English template of a catalogue key.
pub(crate) fn template(key: &str) -> Option<&'static str> {
    CATALOGUE
        .binary_search_by(|(k, _)| (*k).cmp(key))
        .ok()
        .map(|i| CATALOGUE[i].1)
}

/// A number to 3 significant digits, in exponent form when very large or small.
pub(crate) struct Sig(pub f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let mag = x.abs();
        if !(1e-3..1e6).contains(&mag) {
            return if x == 0.0 {
                f.write_str("0")
            } else {
                write!(f, "{x:.2e}")
            };
        }
        let decimals = (2 - mag.log10().floor() as i32).max(0) as usize;
        write!(f, "{x:.decimals$}")
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Value::Index(i) => write!(f, "{}", i + 1),
            Value::Count(n) => write!(f, "{n}"),
            Value::Float(x) => Sig(x).fmt(f),
            Value::Text(t) => f.write_str(t),
        }
    }
}

impl Value {
    fn is_one(&self) -> bool {
        match *self {
            Value::Index(i) => i == 0,
            Value::Count(n) => n == 1,
            Value::Float(x) => x == 1.0,
            Value::Text(_) => false,
        }
    }
}

/// Writes `prefix.code`'s template filled from `details`; the bare code if the key is missing
/// (a test checks that none is).
pub(crate) fn write(
    f: &mut fmt::Formatter<'_>,
    prefix: &str,
    code: &str,
    details: &[(&'static str, Value)],
) -> fmt::Result {
    let key = format!("{prefix}.{code}");
    let Some(mut rest) = template(&key) else {
        return f.write_str(code);
    };
    let value = |name: &str| details.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
    while let Some(open) = rest.find('{') {
        f.write_str(&rest[..open])?;
        let tail = &rest[open + 1..];
        let Some(end) = tail.find(['}', ',']) else {
            f.write_str(&rest[open..])?;
            return Ok(());
        };
        let name = &tail[..end];
        if tail[end..].starts_with('}') {
            match value(name) {
                Some(v) => write!(f, "{v}")?,
                None => write!(f, "{{{name}}}")?,
            }
            rest = &tail[end + 1..];
        } else if let (Some(v), Some((one, other, after))) = (value(name), plural(&tail[end..])) {
            let text = if v.is_one() { one } else { other };
            let mut parts = text.split('#');
            f.write_str(parts.next().unwrap_or(""))?;
            for p in parts {
                write!(f, "{v}{p}")?;
            }
            rest = after;
        } else {
            f.write_str("{")?;
            rest = tail;
        }
    }
    f.write_str(rest)
}

/// Parses `, plural, one {…} other {…}}` into the two forms and what follows.
fn plural(s: &str) -> Option<(&str, &str, &str)> {
    let s = s.strip_prefix(", plural, one {")?;
    let (one, s) = s.split_once('}')?;
    let s = s.strip_prefix(" other {")?;
    let (other, s) = s.split_once('}')?;
    Some((one, other, s.strip_prefix('}')?))
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Filled(&'static str, &'static str, Details);

    impl fmt::Display for Filled {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write(f, self.0, self.1, &self.2)
        }
    }

    #[test]
    fn catalogue_is_sorted_and_found() {
        assert!(CATALOGUE.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(template("error.no_points").is_some());
        assert!(template("error.nonexistent").is_none());
    }

    #[test]
    fn plural_forms_pick_by_the_number() {
        let one = Filled("error", "too_few_points", vec![("found", Value::Count(1))]);
        let two = Filled("error", "too_few_points", vec![("found", Value::Count(2))]);
        assert!(one.to_string().ends_with("but 1 was given"), "{one}");
        assert!(two.to_string().ends_with("but 2 were given"), "{two}");
        assert_eq!(
            plural(", plural, one {# a} other {# b}} x"),
            Some(("# a", "# b", " x"))
        );
        assert_eq!(plural(", plural, one {# a}"), None);
    }

    #[test]
    fn numbers_have_three_significant_digits() {
        assert_eq!(Sig(0.012345).to_string(), "0.0123");
        assert_eq!(Sig(123.456).to_string(), "123");
        assert_eq!(Sig(2.5e7).to_string(), "2.50e7");
        assert_eq!(Value::Index(0).to_string(), "1");
    }
}
