use super::lp::{lp_quality_lower_bound, lp_verdict};
use super::{
    affine_rank, linear_rank, wrench_scale, ClosureSettings, ClosureVerdict, NotClosure,
    UndecidedReason, Wrenches,
};
use crate::math::Real;

/// One facet of the hull of the primitive wrenches: `{ w : normal · w = offset }`, with the hull
/// on the side `normal · w ≤ offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct Facet {
    /// Unit outer normal `u_v`.
    pub normal: Vec<Real>,
    /// Signed distance of the facet's hyperplane from the origin (positive when the origin is
    /// on the hull's side).
    pub offset: Real,
    /// The primitive wrenches (row indices of the input) that are vertices of this facet.
    pub wrenches: Vec<usize>,
}

/// The result of the hull test.
#[derive(Clone, Debug, PartialEq)]
pub struct HullAnalysis {
    /// The verdict.
    pub verdict: ClosureVerdict,
    /// The linear rank of `W_p`.
    pub rank: usize,
    /// `min_v offset_v`: the quality `Q` when FC (distance to the closest facet `F_Q`); zero or
    /// negative otherwise; `None` when no hull could be built. With [`HullMethod::LpBound`]: a
    /// certified lower bound on `Q` for FC grasps, `None` otherwise.
    pub quality: Option<Real>,
    /// The hull's facets (empty when no hull could be built).
    pub facets: Vec<Facet>,
    /// The index of the closest facet `F_Q` in `facets`.
    pub closest: Option<usize>,
    /// Per input wrench: whether it is a vertex of the hull.
    pub is_vertex: Vec<bool>,
    /// How the answer was found.
    pub method: HullMethod,
    /// The largest change made to any coordinate of the wrenches before Qhull built the hull: 0
    /// for the wrenches as given; positive when Qhull failed on them (a precision or topology
    /// error on degenerate input, common above a dozen dimensions) and succeeded on a
    /// deterministic perturbation of them ([`hull_analysis`]). Then `quality` has been lowered
    /// by the most the perturbation can move a support value, so it stays a lower bound on `Q`.
    pub joggle: Real,
}

/// How [`hull_analysis`] answered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HullMethod {
    /// The hull, built with Qhull: facets, exact `Q`.
    Qhull,
    /// No hull (the dimension is above [`ClosureSettings::max_hull_dim`], the hull is over a
    /// facet budget (`final_hull`), or asked for): the
    /// verdict LP decides, `quality` is a certified **lower bound** on `Q`
    /// ([`crate::closure::lp_quality_lower_bound`]), and there are no facets.
    LpBound,
}

crate::labels::labelled_enum!(HullMethod, "closure method", {
    Qhull => "qhull",
    LpBound => "lp-bound",
});

impl HullAnalysis {
    fn without_hull(verdict: ClosureVerdict, rank: usize, m: usize) -> HullAnalysis {
        HullAnalysis {
            verdict,
            rank,
            quality: None,
            facets: vec![],
            closest: None,
            is_vertex: vec![false; m],
            method: HullMethod::Qhull,
            joggle: 0.0,
        }
    }
}

/// The closure test without a hull ([`HullMethod::LpBound`]): the rank check and the verdict LP
/// decide; for FC grasps `quality` is [`lp_quality_lower_bound`] (`≤ Q`, certified), never more;
/// no facets. [`hull_analysis`] answers this way above [`ClosureSettings::max_hull_dim`].
pub fn hull_free_analysis(w: Wrenches<'_>, settings: &ClosureSettings) -> HullAnalysis {
    lp_path(w, settings, None)
}

/// [`hull_analysis`] for rows whose origin is known not to lie clearly outside their hull (the
/// region search's floor test asks Farkas' direction first): above
/// [`ClosureSettings::max_hull_dim`], the certified bound on `Q` is computed first, and when it is
/// positive the verdict LP is skipped. The bound puts a ball of that radius around the origin
/// inside the hull, so the origin is interior and the verdict is force-closure, the answer
/// [`hull_free_analysis`] gives with the same bound; where the bound is not positive it decides as
/// there. On rows with the origin outside, the bound's failing rays are what cost, which is why
/// [`hull_free_analysis`] asks the verdict first.
pub(crate) fn hull_analysis_bound_first(
    w: Wrenches<'_>,
    settings: &ClosureSettings,
) -> HullAnalysis {
    if w.dim == 0 || w.dim <= settings.max_hull_dim() || !w.rows.len().is_multiple_of(w.dim) {
        return hull_analysis(w, settings);
    }
    lp_path(w, settings, Some(lp_quality_lower_bound(w)))
}

/// [`hull_free_analysis`], with the certified bound on `Q` given when already computed
/// (`Some(bound)`): a positive one decides force-closure without the verdict LP, any other is
/// the bound the verdict's force-closure needs.
fn lp_path(
    w: Wrenches<'_>,
    settings: &ClosureSettings,
    bound: Option<Option<Real>>,
) -> HullAnalysis {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    let m = wrenches.len() / dim;
    let rank = linear_rank(wrenches, dim, settings.tolerance());
    let (verdict, quality) = match bound {
        Some(Some(q)) if q > 0.0 => (ClosureVerdict::ForceClosure, Some(q)),
        _ => {
            let lp = lp_verdict(w, settings);
            let quality = if lp.verdict.is_force_closure() {
                bound.unwrap_or_else(|| lp_quality_lower_bound(w))
            } else {
                None
            };
            let verdict = match (lp.verdict, quality) {
                // FC needs its certified quality too: without it the grasp is undecided, never FC.
                (ClosureVerdict::ForceClosure, Some(q)) if q > 0.0 => ClosureVerdict::ForceClosure,
                (ClosureVerdict::ForceClosure, _) => ClosureVerdict::Undecided {
                    reason: UndecidedReason::NoQualityBound,
                },
                (v, _) => v,
            };
            (verdict, quality)
        }
    };
    HullAnalysis {
        verdict,
        rank,
        quality,
        facets: vec![],
        closest: None,
        is_vertex: vec![false; m],
        method: HullMethod::LpBound,
        joggle: 0.0,
    }
}

/// The hull test of conventions §3: rank check, then the convex hull of the primitive wrenches
/// (rows of `wrenches`, each of length `dim`) with Qhull.
///
/// FC iff the rank is full and every facet lies farther than the tolerance from the origin on the
/// far side; `Q = min_v offset_v`. Rank-deficient input is "not FC", never a panic; full-rank input
/// Qhull cannot build as given is built on a seeded perturbation ([`HullAnalysis::joggle`]), and
/// is "undecided" only when every perturbation fails too. Above
/// [`ClosureSettings::max_hull_dim`] it answers without the hull ([`hull_free_analysis`]); for a
/// hull bounded by its facet count instead, see [`hull_analysis_within`].
pub fn hull_analysis(w: Wrenches<'_>, settings: &ClosureSettings) -> HullAnalysis {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    assert!(
        dim > 0 && wrenches.len().is_multiple_of(dim),
        "wrenches must be rows of length dim"
    );
    if dim > settings.max_hull_dim() {
        return hull_free_analysis(w, settings);
    }
    match before_hull(wrenches, dim, settings) {
        BeforeHull::Decided(h) => h,
        BeforeHull::Build(ranks) => {
            from_qhull(plain_build(wrenches, dim), wrenches, dim, settings, ranks)
        }
    }
}

/// Why [`hull_analysis_within`] gave up: Qhull's incremental build of the hull passed the facet
/// budget before it had taken in every point. The figures are those of the last partial build,
/// the one that passed the budget.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "the convex hull of {points} wrenches passed the budget of {max_facets} facets: {facets} facets \
     after adding {vertices_added} vertices to the initial simplex ({builds} Qhull builds)"
)]
#[non_exhaustive]
pub struct HullOverBudget {
    /// The budget asked for.
    pub max_facets: usize,
    /// The facets of the partial hull that passed it.
    pub facets: usize,
    /// The vertices Qhull had added to its initial simplex of `dim + 1` when it stopped.
    pub vertices_added: usize,
    /// The input rows.
    pub points: usize,
    /// Qhull builds made (every one but possibly the last stopped early, `TA<n>`).
    pub builds: usize,
}

/// The most vertices one partial build of [`hull_analysis_within`] adds beyond the previous one:
/// two keeps the build that passes the budget close to a hull known to be within it (a vertex
/// multiplied the facet count by up to 9 on the chains of BENCHMARKS.md) while halving the
/// rebuilds where the count grows slowly.
const MAX_STEP: usize = 2;

/// [`hull_analysis`] with the hull's size bounded by a facet budget rather than by the
/// dimension, so that the hull is computed whenever Qhull can: whatever [`ClosureSettings::max_hull_dim`] says, the hull is built while it has at most
/// `max_facets` facets.
///
/// - `Ok(h)`: `h` is exactly what [`hull_analysis`] returns when it builds the hull (the checks
///   before the hull, Qhull's answer, perturbed or "undecided" as there), and the hull has at most
///   `max_facets` facets.
/// - `Err(over)`: Qhull's build passed `max_facets` facets before it finished; nothing else is
///   known (in principle the finished hull could have fewer facets than a partial one).
///
/// How the budget is enforced, deterministically (facet counts, never the clock): when the upper
/// bound theorem allows at most `max_facets` facets for `m` points in `dim` dimensions, one plain
/// build. Otherwise Qhull's own incremental build is stopped after `n` added vertices (option
/// `TA<n>`) for increasing `n`, each time from scratch, and the facet count read. A build's
/// operations up to its stop are those of the plain build, so a partial hull over the budget, or
/// a Qhull error, is what the plain build would meet too. Each step adds the vertices that the
/// last step's growth rate predicts will double the facet count, no more than it predicts keep
/// within the budget, at least one and at most two; once the points still outside the partial
/// hull are no more than the step, the plain build finishes. So the build that passes the budget
/// adds at most two vertices to a hull within it, and a whole attempt costs one to three times
/// its last build (measured in BENCHMARKS.md, "The whole hull, decided by a facet budget").
pub fn hull_analysis_within(
    w: Wrenches<'_>,
    settings: &ClosureSettings,
    max_facets: usize,
) -> Result<HullAnalysis, HullOverBudget> {
    let Wrenches {
        rows: wrenches,
        dim,
    } = w;
    assert!(
        dim > 0 && wrenches.len().is_multiple_of(dim),
        "wrenches must be rows of length dim"
    );
    let ranks = match before_hull(wrenches, dim, settings) {
        BeforeHull::Decided(h) => return Ok(h),
        BeforeHull::Build(ranks) => ranks,
    };
    let points = wrenches.len() / dim;
    let over = |facets: usize, vertices: usize, builds: usize| HullOverBudget {
        max_facets,
        facets,
        vertices_added: vertices.saturating_sub(dim + 1),
        points,
        builds,
    };
    // Qhull starts from a simplex of dim + 1 facets: a smaller budget is passed before any point.
    if max_facets < dim + 1 {
        return Err(over(dim + 1, dim + 1, 0));
    }
    let (mut added, mut facets, mut builds) = (0, dim + 1, 0);
    let mut growth = None;
    // Points that may still become vertices: those outside the partial hull.
    let mut outside = if max_facet_count(points, dim) <= max_facets {
        0
    } else {
        points - dim - 1
    };
    loop {
        let step = next_step(facets, growth, max_facets);
        if step >= outside {
            builds += 1;
            let built = plain_build(wrenches, dim);
            if let Some((qh, _)) = &built {
                let (f, v) = (qh.num_facets(), qh.num_vertices());
                if f > max_facets {
                    release_short_memory(qh);
                    return Err(over(f, v, builds));
                }
            }
            return Ok(from_qhull(built, wrenches, dim, settings, ranks));
        }
        builds += 1;
        let Some(p) = partial_build(wrenches, dim, added + step) else {
            // The plain build performs the same steps up to here (on every perturbation), and
            // fails the same way.
            return Ok(qhull_failed(ranks, points));
        };
        if p.facets > max_facets {
            return Err(over(p.facets, p.vertices, builds));
        }
        // Stopped by `TA`: it had taken the next point off its outside set and not added it.
        // Finished: it has fewer vertices than asked for, and nothing is left outside.
        outside = if p.vertices >= dim + 1 + added + step {
            p.outside + 1
        } else {
            0
        };
        growth = Some((p.facets as Real / facets as Real).powf(1.0 / step as Real));
        added += step;
        facets = p.facets;
    }
}

/// The vertices the next partial build adds (see [`hull_analysis_within`]): at the last step's
/// growth per vertex `g` (2 before any build, at least 1.1), enough to double `facets`, but no
/// more than keep `g^step · facets` within `max_facets`; between 1 and [`MAX_STEP`].
fn next_step(facets: usize, growth: Option<Real>, max_facets: usize) -> usize {
    let g: Real = growth.unwrap_or(2.0).max(1.1);
    let to_double = (std::f64::consts::LN_2 / g.ln()).ceil();
    let room = ((max_facets as Real / facets.max(1) as Real).ln() / g.ln()).floor();
    to_double.min(room).clamp(1.0, MAX_STEP as Real) as usize
}

/// The upper bound theorem (McMullen): a `d`-polytope with `n ≥ d + 1` vertices has at most
/// `C(n − ⌈d/2⌉, ⌊d/2⌋) + C(n − ⌊d/2⌋ − 1, ⌈d/2⌉ − 1)` facets, the cyclic polytope's count
/// (saturating at `usize::MAX`).
fn max_facet_count(n: usize, d: usize) -> usize {
    let (lo, hi) = (d / 2, d - d / 2);
    if n < d + 1 {
        return d + 1;
    }
    binomial(n - hi, lo).saturating_add(binomial(n - lo - 1, hi - 1))
}

/// `C(a, b)`, saturating at `usize::MAX`.
fn binomial(a: usize, b: usize) -> usize {
    if b > a {
        return 0;
    }
    let b = b.min(a - b);
    let mut c: u128 = 1;
    for i in 1..=b as u128 {
        // Exact: after this step `c` is C(a - b + i, i).
        c = match c.checked_mul(a as u128 - b as u128 + i) {
            Some(x) => x / i,
            None => return usize::MAX,
        };
        if c > usize::MAX as u128 {
            return usize::MAX;
        }
    }
    c as usize
}

/// What a partial build of Qhull leaves.
struct Partial {
    facets: usize,
    vertices: usize,
    /// Points in the facets' outside sets: above the partial hull, not yet processed.
    outside: usize,
}

/// Qhull stopped after adding `added` vertices to its initial simplex (option `TA<n>`), built as
/// [`qhull_build`] builds; `None` when every try fails. Its memory is released like a full hull's.
fn partial_build(wrenches: &[Real], dim: usize, added: usize) -> Option<Partial> {
    let (qh, _) = qhull_build(wrenches, dim, Some(added))?;
    let outside = qh
        .facets()
        .map(|f| f.outside_set().map_or(0, |s| s.size(&qh)))
        .sum();
    let p = Partial {
        facets: qh.num_facets(),
        vertices: qh.num_vertices(),
        outside,
    };
    release_short_memory(&qh);
    Some(p)
}

/// The plain Qhull build of [`hull_analysis`] ([`qhull_build`] to the end).
fn plain_build(wrenches: &[Real], dim: usize) -> Option<(Box<qhull::Qh<'static>>, Real)> {
    qhull_build(wrenches, dim, None)
}

/// Qhull's build of the rows of `wrenches`, stopped after `stop_after` added vertices when given
/// (option `TA<n>`): on the wrenches as given, or, when Qhull fails on them, on the first
/// perturbation of [`JOGGLES`] it builds, with the largest coordinate change made (0: none).
/// `None` when every try fails.
fn qhull_build(
    wrenches: &[Real],
    dim: usize,
    stop_after: Option<usize>,
) -> Option<(Box<qhull::Qh<'static>>, Real)> {
    (0..=JOGGLES.len()).find_map(|level| {
        let (w, size) = joggled(wrenches, level);
        let mut builder = quiet(qhull::Qh::builder().compute(true));
        if let Some(n) = stop_after {
            builder = builder
                .qhull_args([format!("TA{n}")])
                .expect("a decimal option has no NUL byte");
        }
        // Boxed at once: Qhull's state is tens of kilobytes, and each move of it on the way to
        // the caller was a copy (a tenth of an experiment's instructions).
        let qh = Box::new(builder.build_managed(dim, w).ok()?);
        Some((qh, size))
    })
}

/// A file that takes Qhull's messages on this thread, opened once and rewound for each hull;
/// null when it could not be opened.
struct MessageFile(*mut qhull::sys::FILE);

impl Drop for MessageFile {
    #[allow(unsafe_code)]
    fn drop(&mut self) {
        if !self.0.is_null() {
            // SAFETY: the file was opened by `tmpfile` and is closed once, at thread exit, when
            // no hull of this thread is alive (a `Qh` cannot leave the thread that built it).
            unsafe {
                qhull::sys::fclose(self.0);
            }
        }
    }
}

thread_local! {
    #[allow(unsafe_code)]
    // SAFETY: `tmpfile` has no precondition; a null answer is kept and means "not opened".
    static MESSAGES: MessageFile = MessageFile(unsafe { qhull::sys::tmpfile() });
}

/// `builder` with Qhull's messages going to this thread's [`MessageFile`] instead of a temporary
/// file of their own: the `qhull` crate opens and closes one for every hull it builds, system
/// calls that cost an experiment of Algorithm 1's grasps about a sixth of its CPU time
/// (BENCHMARKS.md, "Experiments that stream"). The messages are never read (a failed build is
/// retried on a perturbation, and its message is not shown), so one file, rewound for each hull,
/// does; the library still prints nothing (`tests/integration/closure.rs` checks standard error). When the
/// file could not be opened, the crate's own capture stays.
///
/// With [`MessageFile`]'s opening and closing, this is the library's `unsafe` besides
/// [`release_short_memory`], all of it in this module: it points Qhull's error stream
/// `qh->ferr` at a file that stays open for as long as the thread runs, after option parsing
/// (which writes to the stream only for options this module never passes) and before any point
/// is read.
#[allow(unsafe_code)]
fn quiet(builder: qhull::QhBuilder) -> qhull::QhBuilder {
    let file = MESSAGES.try_with(|m| m.0).unwrap_or(std::ptr::null_mut());
    if file.is_null() {
        return builder;
    }
    // SAFETY: see the doc comment. The closure runs on the thread that builds the hull, the one
    // that opened `file`.
    unsafe {
        builder.capture_stderr(false).with_configure(move |qh| {
            qhull::sys::rewind(file);
            (*qhull::Qh::raw_ptr(qh)).ferr = file;
            Ok(())
        })
    }
}

/// The checks before any hull: their answer, or the linear and affine ranks the hull needs.
enum BeforeHull {
    Decided(HullAnalysis),
    Build((usize, usize)),
}

/// The checks of [`hull_analysis`] that need no hull: non-finite input, too few rows, rank.
fn before_hull(wrenches: &[Real], dim: usize, settings: &ClosureSettings) -> BeforeHull {
    let m = wrenches.len() / dim;
    let tol = settings.tolerance();
    if wrenches.iter().any(|x| !x.is_finite()) {
        // First: the rank's SVD cannot sort NaN singular values (it panics), and no rank means
        // anything here, so it is reported as 0.
        let v = ClosureVerdict::Undecided {
            reason: UndecidedReason::NonFiniteWrench,
        };
        return BeforeHull::Decided(HullAnalysis::without_hull(v, 0, m));
    }
    let rank = linear_rank(wrenches, dim, tol);
    if m < dim + 1 {
        let v = ClosureVerdict::NotForceClosure(NotClosure::TooFewWrenches {
            count: m,
            needed: dim + 1,
        });
        return BeforeHull::Decided(HullAnalysis::without_hull(v, rank, m));
    }
    let arank = affine_rank(wrenches, dim, tol);
    if rank < dim || arank < dim {
        let v = ClosureVerdict::NotForceClosure(NotClosure::RankDeficient {
            rank: rank.min(arank),
            dim,
        });
        return BeforeHull::Decided(HullAnalysis::without_hull(v, rank, m));
    }
    BeforeHull::Build((rank, arank))
}

/// The answer when Qhull fails on full-rank input, as given and on every perturbation of
/// [`JOGGLES`]: undecided (the ranks alone do not say whether the origin is interior).
fn qhull_failed((rank, _): (usize, usize), m: usize) -> HullAnalysis {
    let v = ClosureVerdict::Undecided {
        reason: UndecidedReason::QhullFailed,
    };
    HullAnalysis::without_hull(v, rank, m)
}

/// Reads the facets of a finished Qhull build and the joggle it needed (or takes its failure),
/// then frees its memory.
fn from_qhull(
    built: Option<(Box<qhull::Qh<'_>>, Real)>,
    wrenches: &[Real],
    dim: usize,
    settings: &ClosureSettings,
    ranks: (usize, usize),
) -> HullAnalysis {
    let m = wrenches.len() / dim;
    let tol = settings.tolerance();
    let rank = ranks.0;
    let Some((qh, joggle)) = built else {
        return qhull_failed(ranks, m);
    };
    let mut facets = Vec::new();
    let mut is_vertex = vec![false; m];
    for f in qh.facets() {
        let Some(normal) = f.normal() else { continue };
        let mut ws: Vec<usize> = f
            .vertices()
            .map(|vs| vs.iter().filter_map(|v| v.index(&qh)).collect())
            .unwrap_or_default();
        ws.sort_unstable();
        for &w in &ws {
            if w < m {
                is_vertex[w] = true;
            }
        }
        facets.push(Facet {
            normal: normal.to_vec(),
            offset: -f.offset(),
            wrenches: ws,
        });
    }
    release_short_memory(&qh);
    if facets.is_empty() {
        let v = ClosureVerdict::Undecided {
            reason: UndecidedReason::NoFacets,
        };
        return HullAnalysis::without_hull(v, rank, m);
    }
    let (closest, q) = facets
        .iter()
        .enumerate()
        .map(|(k, f)| (k, f.offset))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("facets is not empty");
    // Each row moved by at most `joggle·√dim`, and so did every support value.
    let q = q - joggle * (dim as Real).sqrt();
    let scale = wrench_scale(wrenches);
    let verdict = if q > tol * scale {
        ClosureVerdict::ForceClosure
    } else {
        ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior)
    };
    HullAnalysis {
        verdict,
        rank,
        quality: Some(q),
        facets,
        closest: Some(closest),
        is_vertex,
        method: HullMethod::Qhull,
        joggle,
    }
}

/// Relative sizes of the perturbations tried when Qhull fails on the wrenches as given, as
/// Qhull's own option `QJ` does, but seeded so that a grasp always gets the same hull.
const JOGGLES: [Real; 3] = [1e-11, 1e-9, 1e-7];

/// The rows Qhull is given at perturbation level `level` (0: `wrenches` as given; `k ≥ 1`: a
/// seeded uniform noise of `JOGGLES[k - 1]` times the largest coordinate added to every
/// coordinate), and the size of that noise. Full-rank input that Qhull cannot triangulate as
/// given (precision and topology errors such as QH6271 on rows lying on many common
/// hyperplanes, as a long chain's do) builds on a perturbation; the seed makes a grasp always get
/// the same hull.
fn joggled(wrenches: &[Real], level: usize) -> (Vec<Real>, Real) {
    use rand::{Rng, SeedableRng};
    if level == 0 {
        return (wrenches.to_vec(), 0.0);
    }
    let size = JOGGLES[level - 1] * wrench_scale(wrenches);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_1e57);
    let w = wrenches
        .iter()
        .map(|x| x + size * rng.random_range(-1.0..=1.0))
        .collect();
    (w, size)
}

/// Frees the memory Qhull keeps in its own short-memory pools, which the `qhull` crate's drop
/// leaves allocated (it calls `qh_freeqhull(qh, !qh_ALL)` without the `qh_memfreeshort` that
/// Qhull's documentation pairs with it): about 13 kB a hull, so a region search of thousands of
/// hulls, or a long experiment in one process, would otherwise grow by gigabytes.
///
/// The library's first `unsafe` block (the others are Qhull's message file, [`quiet`]). It is
/// sound because it runs Qhull's own documented shutdown sequence on a live `qhT` whose facets
/// the caller has finished reading; the crate's drop then calls `qh_freeqhull` again on the
/// cleared structure, where every list is empty and every buffer pointer is null, which Qhull's
/// free routines accept.
#[allow(unsafe_code)]
fn release_short_memory(qh: &qhull::Qh<'_>) {
    use qhull::sys;
    let (mut curlong, mut totlong) = (0, 0);
    // SAFETY: see the doc comment; `qh` is alive and no facet or vertex of it is used after this.
    unsafe {
        let raw = qhull::Qh::raw_ptr(qh);
        sys::qh_freeqhull(raw, !sys::qh_ALL);
        sys::qh_memfreeshort(raw, &mut curlong, &mut totlong);
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_sets::{flat, octahedron, shifted, square};
    use super::*;
    use approx::assert_relative_eq;
    use rand::{Rng, SeedableRng};

    #[test]
    fn sets_around_the_origin_are_fc_with_the_known_quality() {
        for (w, d, q) in [square(), octahedron()] {
            let h = hull_analysis(Wrenches::new(&w, d), &ClosureSettings::default());
            assert_eq!(h.verdict, ClosureVerdict::ForceClosure);
            assert_eq!(h.method, HullMethod::Qhull);
            assert_eq!(h.rank, d);
            assert_relative_eq!(h.quality.unwrap(), q, epsilon = 1e-12);
            let closest = &h.facets[h.closest.unwrap()];
            assert_relative_eq!(closest.offset, q, epsilon = 1e-12);
            // Every facet normal is a unit vector and every facet is at least Q away.
            for f in &h.facets {
                let n2: Real = f.normal.iter().map(|x| x * x).sum();
                assert_relative_eq!(n2, 1.0, epsilon = 1e-12);
                assert!(f.offset >= q - 1e-12);
            }
        }
        // The square's edge midpoint (1, 0) lies on a facet but is no vertex.
        let (w, d, _) = square();
        let h = hull_analysis(Wrenches::new(&w, d), &ClosureSettings::default());
        assert_eq!(h.is_vertex, vec![true, true, true, true, false]);
    }

    #[test]
    fn sets_on_one_side_of_the_origin_are_not_fc() {
        for (w, d) in [shifted(square(), 3.0), shifted(octahedron(), 3.0)] {
            let h = hull_analysis(Wrenches::new(&w, d), &ClosureSettings::default());
            assert_eq!(
                h.verdict,
                ClosureVerdict::NotForceClosure(NotClosure::OriginNotInterior)
            );
            // The closest facet is on the far side of the origin: a negative offset.
            assert!(h.quality.unwrap() < 0.0);
        }
    }

    /// Above the hull's dimension the bound-first test gives `hull_free_analysis`'s answer: on
    /// random rows around the origin (force-closure, the bound positive) and shifted off it (not
    /// force-closure), and in the hull's own dimensions it is `hull_analysis`.
    #[test]
    fn the_bound_first_is_the_hull_free_answer() {
        let low = ClosureSettings::builder().max_hull_dim(3).build().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut fc = 0;
        for trial in 0..60 {
            let d = 4 + trial % 4;
            let m = 2 * d + 2 + trial % 5;
            let shift = if trial % 3 == 0 { 1.5 } else { 0.0 };
            let w: Vec<Real> = (0..m * d)
                .map(|i| rng.random_range(-1.0..1.0) + if i % d == 0 { shift } else { 0.0 })
                .collect();
            let rows = Wrenches::new(&w, d);
            let (a, b) = (
                hull_analysis_bound_first(rows, &low),
                hull_free_analysis(rows, &low),
            );
            assert_eq!(a.verdict, b.verdict, "trial {trial}");
            assert_eq!(a.quality, b.quality, "trial {trial}");
            assert_eq!((a.rank, a.method), (b.rank, b.method));
            fc += usize::from(a.verdict.is_force_closure());
        }
        assert!((10..60).contains(&fc), "{fc} of 60 force-closure");
        let (w, d, _) = octahedron();
        let rows = Wrenches::new(&w, d);
        let s = ClosureSettings::default();
        assert_eq!(hull_analysis_bound_first(rows, &s), hull_analysis(rows, &s));
    }

    #[test]
    fn a_flat_set_is_not_fc_by_rank_never_a_panic() {
        let (w, d) = flat();
        let h = hull_analysis(Wrenches::new(&w, d), &ClosureSettings::default());
        assert!(matches!(
            h.verdict,
            ClosureVerdict::NotForceClosure(NotClosure::RankDeficient { rank: 2, dim: 3 })
        ));
        assert_eq!(h.quality, None);
        assert!(h.facets.is_empty());
        // Too few rows for the dimension: not FC either, before any hull.
        let h = hull_analysis(Wrenches::new(&w[..9], d), &ClosureSettings::default());
        assert!(matches!(
            h.verdict,
            ClosureVerdict::NotForceClosure(NotClosure::TooFewWrenches {
                count: 3,
                needed: 4
            })
        ));
    }

    /// `m` points of `dim` coordinates uniform in [-1, 1], seeded.
    fn random_points(m: usize, dim: usize, seed: u64) -> Vec<Real> {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..m * dim).map(|_| rng.random_range(-1.0..1.0)).collect()
    }

    #[test]
    fn the_upper_bound_theorem_counts() {
        // Triangle, square pyramid's bound (2n - 4 in 3-D), cyclic 4-polytope, 12-D with 24 points.
        assert_eq!(max_facet_count(3, 2), 3);
        assert_eq!(max_facet_count(5, 2), 5);
        assert_eq!(max_facet_count(4, 3), 4);
        assert_eq!(max_facet_count(6, 3), 8);
        assert_eq!(max_facet_count(8, 4), 20);
        assert_eq!(max_facet_count(24, 12), 24_752);
        assert_eq!(max_facet_count(2, 1), 2);
        assert_eq!(max_facet_count(10_000, 200), usize::MAX);
        assert_eq!(binomial(5, 7), 0);
        assert_eq!(binomial(60, 30), 118_264_581_564_861_424);
    }

    #[test]
    fn steps_double_the_facets_and_stay_within_the_budget() {
        // No build yet: one vertex. Slow growth: the cap. Near the budget: one vertex.
        assert_eq!(next_step(13, None, 50_000), 1);
        assert_eq!(next_step(1000, Some(1.2), 50_000), MAX_STEP);
        assert_eq!(next_step(1000, Some(1.0), 50_000), MAX_STEP);
        assert_eq!(next_step(40_000, Some(1.2), 50_000), 1);
        assert_eq!(next_step(50_000, Some(1.5), 50_000), 1);
        assert_eq!(next_step(1000, Some(3.0), 50_000), 1);
    }

    #[test]
    fn within_the_budget_the_answer_is_the_plain_hulls() {
        let always = ClosureSettings::builder()
            .max_hull_dim(usize::MAX)
            .build()
            .unwrap();
        let mut sets = vec![];
        for (w, d, _) in [square(), octahedron()] {
            sets.push((w, d));
        }
        sets.push(shifted(octahedron(), 3.0));
        // Beyond the upper bound theorem's shortcut: partial builds, then the plain one; with
        // points inside the hull, so that a partial build may finish early.
        for (m, d, seed) in [(40, 8, 1), (30, 9, 2), (60, 6, 3)] {
            let mut w = random_points(m, d, seed);
            w.extend(random_points(10, d, seed + 10).iter().map(|x| 0.01 * x));
            sets.push((w, d));
        }
        for (w, d) in sets {
            let plain = hull_analysis(Wrenches::new(&w, d), &always);
            let n = plain.facets.len();
            let within = hull_analysis_within(Wrenches::new(&w, d), &always, n.max(d + 1)).unwrap();
            assert_eq!(within, plain, "{d}-D, {n} facets");
            assert_eq!(
                hull_analysis_within(Wrenches::new(&w, d), &always, usize::MAX).unwrap(),
                plain
            );
            // One facet short: over the budget, from the last build's count.
            let e = hull_analysis_within(Wrenches::new(&w, d), &always, n - 1).unwrap_err();
            assert!(e.facets > n - 1 && e.builds >= 1, "{e:?}");
        }
        // The hull test in a dimension above `max_hull_dim` answers without the hull; the budget
        // builds it anyway.
        let (w, d, q) = octahedron();
        let low = ClosureSettings::builder().max_hull_dim(2).build().unwrap();
        assert_eq!(
            hull_analysis(Wrenches::new(&w, d), &low).method,
            HullMethod::LpBound
        );
        let h = hull_analysis_within(Wrenches::new(&w, d), &low, 100).unwrap();
        assert_eq!(h.method, HullMethod::Qhull);
        assert_relative_eq!(h.quality.unwrap(), q, epsilon = 1e-12);
    }

    #[test]
    fn over_the_budget_it_stops_after_a_few_vertices() {
        // 40 random points in 20-D: the whole hull has millions of facets; a budget of 2000 is
        // passed after a handful of vertices, in a few small builds.
        let (m, d) = (40, 20);
        let w = random_points(m, d, 7);
        let settings = ClosureSettings::default();
        let t = std::time::Instant::now();
        let e = hull_analysis_within(Wrenches::new(&w, d), &settings, 2000).unwrap_err();
        let elapsed = t.elapsed();
        assert_eq!(e.max_facets, 2000);
        assert_eq!(e.points, m);
        assert!(e.facets > 2000, "{e:?}");
        // At most two vertices past a hull within the budget, each multiplying the count by at
        // most d when its facets are simplicial.
        assert!(e.facets <= 2000 * d * d, "{e:?}");
        assert!(e.vertices_added < m - d - 1, "{e:?}");
        assert!(e.builds <= e.vertices_added, "{e:?}");
        assert!(elapsed.as_secs() < 30, "{elapsed:?}");
        // The same answer every time: facet counts, not the clock.
        assert_eq!(
            hull_analysis_within(Wrenches::new(&w, d), &settings, 2000),
            Err(e.clone())
        );
        assert!(e.to_string().contains("2000 facets"), "{e}");
    }

    #[test]
    fn degenerate_input_never_panics_whatever_the_budget() {
        let (flat_w, flat_d) = flat();
        let (sq, _, _) = square();
        let same = vec![0.5; 4 * 6];
        let nan = vec![1.0, f64::NAN, -1.0, 1.0, -1.0, -1.0, 1.0, -1.0];
        // Thin in one direction: Qhull's precision limits, with the rank full.
        let mut thin = random_points(30, 5, 4);
        for r in thin.chunks_mut(5) {
            r[4] *= 1e-13;
        }
        let cases: Vec<(&[Real], usize)> = vec![
            (&flat_w, flat_d),
            (&flat_w[..9], flat_d),
            (&sq[..0], 2),
            (&same, 6),
            (&nan, 2),
            (&thin, 5),
        ];
        for (w, d) in cases {
            for budget in [0, 1, d + 1, 50, usize::MAX] {
                if let Ok(h) =
                    hull_analysis_within(Wrenches::new(w, d), &ClosureSettings::default(), budget)
                {
                    assert!(h.facets.len() <= budget);
                    assert!(!h.verdict.is_force_closure() || d == 5);
                }
            }
        }
        // The flat set is decided before any hull, so even a zero budget answers.
        let h = hull_analysis_within(
            Wrenches::new(&flat_w, flat_d),
            &ClosureSettings::default(),
            0,
        )
        .unwrap();
        assert!(matches!(
            h.verdict,
            ClosureVerdict::NotForceClosure(NotClosure::RankDeficient { .. })
        ));
    }
}
