//! Which transform family is fitted.

use crate::Error;

/// The transform model fitted to the common points, always `B → A`: `a = S·R·b + T`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Model {
    /// Seven parameters: rotation, translation and a free scale. The paper's method, and the
    /// default.
    #[default]
    Similarity,
    /// Six parameters: rotation and translation, scale fixed at 1 (the paper's "centre method").
    Rigid,
    /// Six parameters with the scale fixed at a given factor, for example from temperature
    /// compensation.
    FixedScale(f64),
}

impl Model {
    /// A fixed-scale model from a scale given in parts per million: `S = 1 + ppm·10⁻⁶`.
    pub fn fixed_scale_ppm(ppm: f64) -> Model {
        Model::FixedScale(1.0 + ppm * 1e-6)
    }

    /// Number of estimated parameters: 7 for [`Model::Similarity`], 6 otherwise.
    pub fn parameter_count(&self) -> usize {
        match self {
            Model::Similarity => 7,
            Model::Rigid | Model::FixedScale(_) => 6,
        }
    }

    /// Whether the scale is estimated.
    pub fn fits_scale(&self) -> bool {
        matches!(self, Model::Similarity)
    }

    /// Checks the model's own parameters.
    ///
    /// # Errors
    /// [`Error::InvalidScale`] when a fixed scale is not positive and finite.
    pub fn validate(&self) -> Result<(), Error> {
        match *self {
            Model::FixedScale(scale) if !(scale.is_finite() && scale > 0.0) => {
                Err(Error::InvalidScale { scale })
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ppm_maps_to_factor() {
        assert_eq!(Model::fixed_scale_ppm(12.5), Model::FixedScale(1.0000125));
        assert_eq!(Model::fixed_scale_ppm(0.0), Model::FixedScale(1.0));
    }

    #[test]
    fn parameter_counts() {
        assert_eq!(Model::Similarity.parameter_count(), 7);
        assert_eq!(Model::Rigid.parameter_count(), 6);
        assert_eq!(Model::FixedScale(1.1).parameter_count(), 6);
    }

    #[test]
    fn fixed_scale_must_be_positive_and_finite() {
        for s in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(Model::FixedScale(s).validate().is_err(), "{s}");
        }
        assert!(Model::FixedScale(0.5).validate().is_ok());
    }
}
