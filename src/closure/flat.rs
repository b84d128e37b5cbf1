//! A hull analysis with its facets laid out flat, for the region search's inner loop.
//!
//! [`HullAnalysis`] keeps each facet's normal and vertex list in vectors of their own: two
//! allocations a facet, so that building, copying and dropping the hulls of the search's
//! sub-polytope bases (about ninety facets in 6-D) was a sixth of its time (BENCHMARKS.md, "The
//! region search and Qhull's fixed costs, profiled a third time"). [`FlatHull`] holds the same
//! numbers in four vectors. It is
//! crate-internal: what a caller reads is always a [`HullAnalysis`], converted from it facet for
//! facet, so the two say exactly the same thing.

use super::hull::{Facet, HullAnalysis, HullMethod};
use super::{ClosureVerdict, Wrenches};
use crate::math::Real;

/// [`HullAnalysis`] with the facets in flat vectors: facet `f` has the unit normal
/// `normal(f)`, the offset `offset(f)` and the vertices (row indices) `vertices(f)`, in the order
/// the hull gave them.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FlatHull {
    /// [`HullAnalysis::verdict`].
    pub(crate) verdict: ClosureVerdict,
    /// [`HullAnalysis::rank`].
    pub(crate) rank: usize,
    /// [`HullAnalysis::quality`].
    pub(crate) quality: Option<Real>,
    /// [`HullAnalysis::closest`].
    pub(crate) closest: Option<usize>,
    /// [`HullAnalysis::is_vertex`].
    pub(crate) is_vertex: Vec<bool>,
    /// [`HullAnalysis::method`].
    pub(crate) method: HullMethod,
    /// [`HullAnalysis::joggle`].
    pub(crate) joggle: Real,
    /// The length of each normal.
    dim: usize,
    /// The normals, `dim` numbers a facet.
    normals: Vec<Real>,
    offsets: Vec<Real>,
    /// Facet `f`'s vertices are `vertices[ends[f] - count..ends[f]]`: `ends[f]` is where they end.
    ends: Vec<usize>,
    vertices: Vec<usize>,
}

impl FlatHull {
    /// An analysis without facets yet (dimension `dim`), to which [`FlatHull::push`] adds them.
    pub(crate) fn new(dim: usize, facets: usize, is_vertex: Vec<bool>) -> FlatHull {
        FlatHull {
            verdict: ClosureVerdict::ForceClosure,
            rank: dim,
            quality: None,
            closest: None,
            is_vertex,
            method: HullMethod::Qhull,
            joggle: 0.0,
            dim,
            normals: Vec::with_capacity(facets * dim),
            offsets: Vec::with_capacity(facets),
            ends: Vec::with_capacity(facets),
            vertices: Vec::with_capacity(facets * dim),
        }
    }

    /// Adds a facet: the normal's first `dim` numbers, its offset and its vertices.
    pub(crate) fn push(
        &mut self,
        normal: &[Real],
        offset: Real,
        vertices: impl IntoIterator<Item = usize>,
    ) {
        self.normals.extend_from_slice(&normal[..self.dim]);
        self.offsets.push(offset);
        self.vertices.extend(vertices);
        self.ends.push(self.vertices.len());
    }

    /// The same analysis, flat.
    pub(crate) fn from_analysis(h: &HullAnalysis) -> FlatHull {
        let dim = h.facets.first().map_or(0, |f| f.normal.len());
        let mut flat = FlatHull::new(dim, h.facets.len(), h.is_vertex.clone());
        for f in &h.facets {
            flat.push(&f.normal, f.offset, f.wrenches.iter().copied());
        }
        FlatHull {
            verdict: h.verdict.clone(),
            rank: h.rank,
            quality: h.quality,
            closest: h.closest,
            method: h.method,
            joggle: h.joggle,
            ..flat
        }
    }

    /// The same analysis as a [`HullAnalysis`]: [`FlatHull::from_analysis`] undone exactly.
    pub(crate) fn to_analysis(&self) -> HullAnalysis {
        HullAnalysis {
            verdict: self.verdict.clone(),
            rank: self.rank,
            quality: self.quality,
            facets: (0..self.facet_count())
                .map(|f| Facet {
                    normal: self.normal(f).to_vec(),
                    offset: self.offset(f),
                    wrenches: self.vertices(f).to_vec(),
                })
                .collect(),
            closest: self.closest,
            is_vertex: self.is_vertex.clone(),
            method: self.method,
            joggle: self.joggle,
        }
    }

    /// How many facets.
    pub(crate) fn facet_count(&self) -> usize {
        self.offsets.len()
    }

    /// Facet `f`'s unit outer normal.
    pub(crate) fn normal(&self, f: usize) -> &[Real] {
        &self.normals[f * self.dim..(f + 1) * self.dim]
    }

    /// Every facet's unit outer normal, in facet order (facet `f`'s is [`FlatHull::normal`]).
    pub(crate) fn normals(&self) -> Wrenches<'_> {
        Wrenches::new(&self.normals, self.dim)
    }

    /// Facet `f`'s offset ([`Facet::offset`]).
    pub(crate) fn offset(&self, f: usize) -> Real {
        self.offsets[f]
    }

    /// Every facet's offset, in order.
    pub(crate) fn offsets(&self) -> &[Real] {
        &self.offsets
    }

    /// Facet `f`'s vertices (row indices of the input).
    pub(crate) fn vertices(&self, f: usize) -> &[usize] {
        let start = if f == 0 { 0 } else { self.ends[f - 1] };
        &self.vertices[start..self.ends[f]]
    }
}

#[cfg(test)]
mod tests {
    use super::super::hull_analysis;
    use super::super::test_sets::{flat, octahedron, shifted, square};
    use super::*;
    use crate::closure::{ClosureSettings, Wrenches};

    #[test]
    fn a_flat_hull_says_what_its_analysis_says() {
        let sets = [
            (square().0, square().1),
            (octahedron().0, octahedron().1),
            shifted(square(), 5.0),
            flat(),
        ];
        for (w, d) in sets {
            let h = hull_analysis(Wrenches::new(&w, d), &ClosureSettings::default());
            let f = FlatHull::from_analysis(&h);
            assert_eq!(f.to_analysis(), h);
            assert_eq!(f.facet_count(), h.facets.len());
            for (k, facet) in h.facets.iter().enumerate() {
                assert_eq!(f.normal(k), &facet.normal[..]);
                assert_eq!(f.offset(k), facet.offset);
                assert_eq!(f.vertices(k), &facet.wrenches[..]);
            }
        }
    }
}
