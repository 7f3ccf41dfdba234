//! Conversions at the boundary: flat arrays to point triples, names to models, errors to
//! `JsError`s that carry a machine-readable code and details.
//!
//! Nothing here formats a float as text: floats cross as `"f64:<16 hex digits of the bits>"`,
//! exact and cheap, and the TypeScript side writes every message from its catalogues. That keeps
//! Rust's float formatting (and the core's English `Display` texts) out of the wasm.

use procrustes::{Error, Model, Value, Warning};
use wasm_bindgen::JsError;

/// Views a flat x, y, z array as points.
pub(crate) fn triples<'a>(flat: &'a [f64], frame: &str) -> Result<&'a [[f64; 3]], JsError> {
    let (points, rest) = flat.as_chunks::<3>();
    if rest.is_empty() {
        Ok(points)
    } else {
        Err(shape_error(frame, 3))
    }
}

pub(crate) fn shape_error(what: &str, per_item: usize) -> JsError {
    JsError::new(&format!(
        "shape\t{{\"what\":\"{what}\",\"per\":{per_item}}}"
    ))
}

pub(crate) fn model(kind: &str, fixed_scale: f64) -> Result<Model, JsError> {
    let model = match kind {
        "similarity" => Model::Similarity,
        "rigid" => Model::Rigid,
        "fixed_scale" => Model::FixedScale(fixed_scale),
        other => {
            return Err(JsError::new(&format!(
                "model\t{{\"model\":{}}}",
                json_string(other)
            )))
        }
    };
    model.validate().map_err(|e| error(&e))?;
    Ok(model)
}

pub(crate) fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A float for the details: always its bits as `"f64:…"`, NaN and infinities included, so the
/// user sees the value given (JSON has no NaN; a null once printed as "weight — is not allowed").
pub(crate) fn json_number(x: f64) -> String {
    format!("\"f64:{:016x}\"", x.to_bits())
}

/// The core's named figures as JSON members, without braces. Indices stay 0-based: the
/// TypeScript side names the point.
fn members(details: &[(&'static str, Value)]) -> String {
    let items: Vec<String> = details
        .iter()
        .map(|(name, v)| {
            let v = match *v {
                Value::Index(i) | Value::Count(i) => i.to_string(),
                Value::Float(x) => json_number(x),
                Value::Text(t) => json_string(t),
            };
            format!("{}:{v}", json_string(name))
        })
        .collect();
    items.join(",")
}

pub(crate) fn error(e: &Error) -> JsError {
    JsError::new(&error_text(e))
}

/// `code<TAB>details-json`, the message of [`error`]'s `JsError`.
pub(crate) fn error_text(e: &Error) -> String {
    format!("{}\t{{{}}}", e.code(), members(&e.details()))
}

/// A warning as a JSON object: `code` and the figures it carries.
pub(crate) fn warning_json(w: &Warning) -> String {
    let rest = members(&w.details());
    let sep = if rest.is_empty() { "" } else { "," };
    format!("{{\"code\":{}{sep}{rest}}}", json_string(w.code()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use procrustes::{Axis, Frame};

    fn parts(e: &Error) -> String {
        format!("{}\t{{{}}}", e.code(), members(&e.details()))
    }

    #[test]
    fn json_escapes_and_numbers() {
        assert_eq!(json_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
        assert_eq!(json_number(1.0), "\"f64:3ff0000000000000\"");
        assert_eq!(json_number(-2.5), "\"f64:c004000000000000\"");
        assert_eq!(json_number(f64::INFINITY), "\"f64:7ff0000000000000\"");
        assert_eq!(json_number(f64::NEG_INFINITY), "\"f64:fff0000000000000\"");
        assert_eq!(
            json_number(f64::NAN),
            format!("\"f64:{:016x}\"", f64::NAN.to_bits())
        );
    }

    #[test]
    fn errors_keep_indices_zero_based() {
        let e = Error::NonFinite {
            frame: Frame::B,
            point: 7,
            axis: Axis::Y,
        };
        assert_eq!(
            parts(&e),
            "non_finite\t{\"frame\":\"B\",\"point\":7,\"axis\":\"y\"}"
        );
        assert_eq!(parts(&Error::NoBars), "no_bars\t{}");
    }

    #[test]
    fn a_nan_weight_crosses_as_its_bits_not_null() {
        let e = Error::InvalidWeight {
            point: 2,
            weight: f64::NAN,
        };
        let text = parts(&e);
        assert!(
            text.starts_with("invalid_weight\t{\"point\":2,\"weight\":\"f64:7ff8"),
            "{text}"
        );
        assert!(!text.contains("null"));
    }

    #[test]
    fn warnings_carry_code_and_figures() {
        let w = warning_json(&Warning::DuplicatePoint {
            frame: Frame::A,
            first: 0,
            second: 4,
        });
        assert_eq!(
            w,
            "{\"code\":\"duplicate_point\",\"frame\":\"A\",\"first\":0,\"second\":4}"
        );
        let r = warning_json(&Warning::LargeScale { ppm: 1.0 });
        assert_eq!(
            r,
            "{\"code\":\"large_scale\",\"ppm\":\"f64:3ff0000000000000\"}"
        );
        assert_eq!(
            warning_json(&Warning::GimbalLock),
            "{\"code\":\"gimbal_lock\"}"
        );
    }
}
