//! What a region is: one per contact, a set of points of `Ω`, grown by a rule.

/// Which test admits a neighbouring point into a region (conventions §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegionRule {
    /// Algorithm 2 as printed: one of the point's primitive wrenches lies beyond every `H'_v`
    /// over the facets of **both** old primitives.
    Paper,
    /// Per primitive (Roa & Suárez): for each old primitive that is a hull vertex, one new
    /// primitive lies beyond the `H'_v` of that primitive's facets. Never smaller regions.
    Primitive,
}

crate::labels::labelled_enum!(RegionRule, "rule", {
    Paper => "paper",
    Primitive => "primitive",
});

/// One region per contact: global indices into `Ω`, the contact's own point first.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRegion {
    /// The contact (index into the grasp).
    pub contact: usize,
    /// The body the region lies on.
    pub body: usize,
    /// Global indices into `Ω`, in flood-fill order, starting with the contact's own point.
    pub indices: Vec<usize>,
}
