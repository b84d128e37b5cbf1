//! The wrenches every closure test reads: rows of one length, laid out flat.

use crate::math::Real;

/// A view of `rows.len() / dim` wrenches of dimension `dim`, one after another in `rows`: what
/// the hull, the LP and the filters of this module read. The planar and the spatial tables both
/// lay their primitive wrenches out this way, so one view serves every geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrenches<'a> {
    /// The wrenches' components, wrench after wrench.
    pub rows: &'a [Real],
    /// The length of each wrench: the wrench space's dimension.
    pub dim: usize,
}

impl<'a> Wrenches<'a> {
    /// The wrenches of `rows`, `dim` numbers each.
    pub fn new(rows: &'a [Real], dim: usize) -> Wrenches<'a> {
        Wrenches { rows, dim }
    }

    /// How many wrenches (0 for a dimension of 0).
    pub fn count(&self) -> usize {
        self.rows.len().checked_div(self.dim).unwrap_or(0)
    }

    /// Wrench `k`.
    pub fn row(&self, k: usize) -> &'a [Real] {
        &self.rows[k * self.dim..(k + 1) * self.dim]
    }
}
