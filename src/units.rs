//! Units. The model is dimensionless (docs/model.md §1): lengths in units of the cube root of the
//! preferred cell volume (the volume term's target is 1), energies in units of the lateral
//! surface tension times that length squared. The mechanics figures measure lengths and energies
//! in the units of the regular hexagonal prism of height h0 below.

/// Length unit of the mechanics plots: the edge of the regular hexagon of unit volume at height
/// h0, `l0 = sqrt(2/(3√3 h0))`.
pub fn l0(h0: f64) -> f64 {
    (2.0 / (3.0 * 3f64.sqrt() * h0)).sqrt()
}

/// Energy unit of the mechanics plots: the lateral energy of that junction, `w0 = l0 h0`.
pub fn w0(h0: f64) -> f64 {
    l0(h0) * h0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hexagon_of_area_one_over_h0_has_edge_l0() {
        let h0 = 1.5;
        let l = l0(h0);
        assert!((1.5 * 3f64.sqrt() * l * l - 1.0 / h0).abs() < 1e-15);
        assert!((w0(h0) - l * h0).abs() < 1e-15);
    }
}
