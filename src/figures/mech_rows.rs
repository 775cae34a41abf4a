//! The rows of the mechanics figures' tables (Fig. 3, S6–S10), one struct per table
//! (`crate::table`; columns documented in docs/data.md). Energies are over w0 and lengths over
//! l0 of the row's height, as the column names say.

use serde::Serialize;

/// A row of `fig3_a.csv`: one strain of the pure shear at q_a0 = 3.95 (docs/data.md).
#[derive(Default, Serialize)]
pub(super) struct ShearPoint {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub xi: f64,
    pub dw_over_w0: f64,
}

/// A row of `fig3_b.csv`: one tissue's harmonic-fit G at one q_a0.
#[derive(Default, Serialize)]
pub(super) struct Modulus {
    pub model: &'static str,
    pub h0: f64,
    pub seed: u64,
    pub qa0: f64,
    pub g_over_w0: f64,
    pub g_se_over_w0: f64,
}

/// A row of `fig3_c.csv`: one junction's T1 barrier at q_a0 = 3.95.
#[derive(Default, Serialize)]
pub(super) struct Barrier {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub l_over_l0: f64,
    pub dw4_over_w0: f64,
}

/// A row of `fig3_d.csv`: the junctions' mean barrier at one q_a0.
#[derive(Default, Serialize)]
pub(super) struct MeanBarrier {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub mean_dw4_over_w0: f64,
    pub sd_dw4_over_w0: f64,
}

/// A row of `figS6_dw.csv`: one term's part of Δw at one strain.
#[derive(Default, Serialize)]
pub(super) struct TermShearPoint {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub term: &'static str,
    pub xi: f64,
    pub dw_over_w0: f64,
}

/// A row of `figS6_modulus.csv`: one term's part of G at one q_a0.
#[derive(Default, Serialize)]
pub(super) struct TermModulus {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub term: &'static str,
    pub g_over_w0: f64,
    pub g_se_over_w0: f64,
}

/// A row of `figS7.csv`: one completed T1 of the full (`3d`) or the lateral-tension model.
#[derive(Default, Serialize)]
pub(super) struct AfterT1 {
    pub model: &'static str,
    pub h0: f64,
    pub l_over_l0: f64,
    pub dw_after_over_w0: f64,
    pub new_l_over_l0: f64,
    pub dw4_over_w0: f64,
    pub relation_over_w0: f64,
}

/// A row of `figS8_barrier.csv`: one term's part of one junction's barrier.
#[derive(Default, Serialize)]
pub(super) struct TermBarrier {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub term: &'static str,
    pub l_over_l0: f64,
    pub dw4_over_w0: f64,
}

/// A row of `figS8_mean.csv`: one term's part of the junctions' mean barrier at one q_a0.
#[derive(Default, Serialize)]
pub(super) struct TermMeanBarrier {
    pub model: &'static str,
    pub h0: f64,
    pub qa0: f64,
    pub term: &'static str,
    pub mean_dw4_over_w0: f64,
    pub sd_dw4_over_w0: f64,
}

/// A row of `figS9_a.csv`: h0 times the perimeter part of Δw at one strain (q_a0 = 3.6).
#[derive(Default, Serialize)]
pub(super) struct S9Shear {
    pub h0: f64,
    pub qa0: f64,
    pub xi: f64,
    pub h0_dw_p: f64,
}

/// A row of `figS9_b.csv`: h0 times the perimeter part of G less its value at q_a0 = 4.
#[derive(Default, Serialize)]
pub(super) struct S9Modulus {
    pub h0: f64,
    pub qa0: f64,
    pub h0_delta_g_p: f64,
}

/// A row of `figS9_c.csv`: h0 times the perimeter part of one junction's barrier (q_a0 = 3.6).
#[derive(Default, Serialize)]
pub(super) struct S9Barrier {
    pub h0: f64,
    pub qa0: f64,
    pub l_over_l0: f64,
    pub h0_dw4_p: f64,
}

/// A row of `figS9_d.csv`: h0 times the perimeter part of the mean barrier less its value at
/// q_a0 = 4.
#[derive(Default, Serialize)]
pub(super) struct S9MeanBarrier {
    pub h0: f64,
    pub qa0: f64,
    pub h0_delta_mean_dw4_p: f64,
}

/// A row of `figS10.csv`: the ordered tissue's G and mean barrier at one q_a0.
#[derive(Default, Serialize)]
pub(super) struct S10Row {
    pub qa0: f64,
    pub g_over_w0: f64,
    pub g_se_over_w0: f64,
    pub mean_dw_over_w0: f64,
    pub sd_dw_over_w0: f64,
}
