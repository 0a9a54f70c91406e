//! Axial force from a thrust at the rear end (the seed's Eq. 6).

use crate::error::{finite, non_negative, positive, ElementError};

/// Axial force (tension positive, so negative under thrust) of every segment of a beam that is
/// pushed by `thrust` (N, compressive) at its rear (start) end and accelerates as a whole.
///
/// Segment `m` carries the inertia of everything in front of its centre of gravity, Eq. (6):
/// `S_m = −T/M₀·[M₀ − Σ_{k<m} m̄_k l_k − ½ m̄_m l_m]`, `M₀ = Σ m̄_k l_k`.
/// `segments` lists `(length, mass_per_length)` from the rear end.
///
/// # Errors
/// [`ElementError`] if the thrust is not finite, a length is not positive, a mass is negative,
/// or the beam has no mass (no acceleration can be defined).
pub fn thrust_axial_forces(segments: &[(f64, f64)], thrust: f64) -> Result<Vec<f64>, ElementError> {
    let thrust = finite("thrust", "thrust", thrust)?;
    let mut total = 0.0;
    for &(l, m) in segments {
        total += positive("beam segment", "length", l)? * non_negative("beam segment", "mass_per_length", m)?;
    }
    if thrust == 0.0 {
        return Ok(vec![0.0; segments.len()]);
    }
    if total <= 0.0 {
        return Err(ElementError::NonPositive {
            element: "thrust",
            parameter: "beam mass",
            value: total,
        });
    }
    let mut behind = 0.0;
    Ok(segments
        .iter()
        .map(|&(l, m)| {
            let s = -thrust / total * (total - behind - 0.5 * m * l);
            behind += m * l;
            s
        })
        .collect())
}
