//! A given grasp: contacts written `BODY:INDEX`, and the grasp decided by the hull and by LP.

use crate::closure::{
    clearly_force_closure, hull_analysis, lp_analysis, small_hull_steering, wrench_scale,
    ClosureSettings, HullAnalysis, LpAnalysis, Separators, Wrenches, SEPARATION,
};
use crate::math::Real;
use crate::planar::boundary::Boundary;
use crate::planar::model::PlanarModel;
use crate::planar::wrench::WrenchTable;
use crate::surface::{ContactSurface, ContactWrenches};

/// Why a contact written `BODY:INDEX` names no boundary point. The message starts with the text
/// in quotes, so a front end can put the option's name before it (`--contact 'a:9': ...`).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactError {
    /// Not of the form `BODY:INDEX`.
    #[error("'{text}': expected BODY:INDEX")]
    Syntax {
        /// The text.
        text: String,
    },
    /// No body of that name or number.
    #[error("'{text}': no body '{body}'")]
    UnknownBody {
        /// The text.
        text: String,
        /// The body part.
        body: String,
    },
    /// The index is not a whole number from 0 (a negative index or a word): the message names
    /// the body's valid range, which is what the user needs to correct it.
    #[error(
        "'{text}': index '{index}' is not a boundary point of body '{body}', which has {} \
         (indices 0 to {})",
        crate::labels::count(*.count, "boundary point", "boundary points"),
        .count.saturating_sub(1)
    )]
    BadIndex {
        /// The text.
        text: String,
        /// The index part.
        index: String,
        /// The body's name.
        body: String,
        /// Its number of boundary points.
        count: usize,
    },
    /// The index is past the body's boundary points.
    #[error(
        "'{text}': body '{body}' has {} (indices 0 to {})",
        crate::labels::count(*.count, "boundary point", "boundary points"),
        .count.saturating_sub(1)
    )]
    OutOfRange {
        /// The text.
        text: String,
        /// The body's name.
        body: String,
        /// Its number of boundary points.
        count: usize,
    },
    /// The same boundary point as an earlier contact: that is one finger, not two.
    #[error(
        "'{text}': the same point as contact {first} ('{earlier}'); a grasp takes each point once"
    )]
    Repeated {
        /// The text.
        text: String,
        /// The earlier contact's text.
        earlier: String,
        /// The earlier contact's place in the grasp, from 1.
        first: usize,
    },
}

/// The global index into `Ω` of a contact written `BODY:INDEX`: a body name (or number) and an
/// index among that body's boundary points, as `chaingrasp check --contact` and the report's
/// contacts (`body`, `index`) write it.
pub fn parse_contact(
    model: &PlanarModel,
    boundary: &Boundary,
    text: &str,
) -> Result<usize, ContactError> {
    let (body, index) = text.rsplit_once(':').ok_or_else(|| ContactError::Syntax {
        text: text.to_string(),
    })?;
    let b = model
        .body_index(body)
        .or_else(|| {
            body.parse::<usize>()
                .ok()
                .filter(|&b| b < model.body_count())
        })
        .ok_or_else(|| ContactError::UnknownBody {
            text: text.to_string(),
            body: body.to_string(),
        })?;
    let k: usize = index.parse().map_err(|_| ContactError::BadIndex {
        text: text.to_string(),
        index: index.to_string(),
        body: model.bodies()[b].name.clone(),
        count: boundary.body_range(b).len(),
    })?;
    boundary
        .global_index(b, k)
        .ok_or_else(|| ContactError::OutOfRange {
            text: text.to_string(),
            body: model.bodies()[b].name.clone(),
            count: boundary.body_range(b).len(),
        })
}

/// The grasp written as contacts `BODY:INDEX` ([`parse_contact`] each), refusing a point given
/// twice ([`ContactError::Repeated`]): two fingers cannot stand on one point.
pub fn parse_grasp<S: AsRef<str>>(
    model: &PlanarModel,
    boundary: &Boundary,
    texts: &[S],
) -> Result<Vec<usize>, ContactError> {
    let mut grasp: Vec<usize> = Vec::with_capacity(texts.len());
    for text in texts {
        let text = text.as_ref();
        let i = parse_contact(model, boundary, text)?;
        if let Some(k) = grasp.iter().position(|&j| j == i) {
            return Err(ContactError::Repeated {
                text: text.to_string(),
                earlier: texts[k].as_ref().to_string(),
                first: k + 1,
            });
        }
        grasp.push(i);
    }
    Ok(grasp)
}

/// The pairs of contacts of `grasp` (places in the grasp) closer than the boundary's finger
/// width, with their distance: a grasp that two fingers of that width cannot take
/// (`docs/conventions.md` §9). Empty with no finger width.
pub fn contacts_too_close(boundary: &Boundary, grasp: &[usize]) -> Vec<(usize, usize, Real)> {
    let pts = boundary.points();
    let mut out = Vec::new();
    for k in 0..grasp.len() {
        for l in 0..k {
            if !boundary.apart(grasp[l], grasp[k]) {
                let d = (pts[grasp[l]].position - pts[grasp[k]].position).norm();
                out.push((l, k, d));
            }
        }
    }
    out
}

/// A given grasp decided two ways, side by side: what `chaingrasp check` reports (with
/// [`crate::report::check_report`]).
#[derive(Clone, Debug)]
pub struct GraspCheck {
    /// The hull test (verdict, `Q`, facets).
    pub hull: HullAnalysis,
    /// The LP test; its ray quality is measured along the normal of the hull's closest facet.
    pub lp: LpAnalysis,
}

/// Decides the grasp `grasp` (global indices into `Ω`) by the hull and by LP.
pub fn check_grasp(table: &WrenchTable, grasp: &[usize], closure: &ClosureSettings) -> GraspCheck {
    let hull = hull_analysis(
        Wrenches::new(&table.grasp_primitives(grasp), table.dim()),
        closure,
    );
    let lp = lp_beside_hull(table, grasp, &hull, closure);
    GraspCheck { hull, lp }
}

/// Grasps [`check_many`] decides on one thread before it starts others: below this, starting a
/// thread costs more than the hulls.
const MANY_PER_THREAD: usize = 64;

/// Directions each thread of [`check_many`] keeps to refute grasps without a hull: enough for the
/// few ways random grasps of one contact plan fail, few enough that a force-closure grasp, which
/// none of them separates, pays little for trying them.
const MANY_SEPARATORS: usize = 16;

/// What decided a grasp in [`check_many_labelled`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ManyMethod {
    /// Not force-closure: one coordinate of the wrench space has no negative (or no positive)
    /// entry, so the origin is not inside the hull.
    Coordinate,
    /// Not force-closure: a direction that separated an earlier grasp has every row beyond a
    /// hyperplane through the origin by more than round-off, so the origin is outside the hull.
    Separator,
    /// The small hull ([`crate::closure::quick_closure`]'s build): not force-closure, or
    /// force-closure with its `Q`, which is Qhull's to round-off.
    SmallHull,
    /// Qhull's hull, where the small hull does not serve the rows.
    Qhull,
}

impl ManyMethod {
    /// A short label: `coordinate`, `separator`, `small_hull` or `qhull`.
    pub fn label(&self) -> &'static str {
        match self {
            ManyMethod::Coordinate => "coordinate",
            ManyMethod::Separator => "separator",
            ManyMethod::SmallHull => "small_hull",
            ManyMethod::Qhull => "qhull",
        }
    }
}

/// One grasp decided by [`check_many_labelled`]: its `Q` when force-closure, and what decided.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ManyCheck {
    /// `Q` of a force-closure grasp, `None` for the others.
    pub quality: Option<Real>,
    /// What decided the grasp.
    pub method: ManyMethod,
}

/// The hull test of many grasps at once (global indices into `Ω`, each as [`check_grasp`] takes
/// it), on up to `threads` threads: `Q` of each force-closure grasp, `None` for the others. The
/// verdict is [`check_grasp`]'s hull verdict; `Q` is its hull's to a relative `1e-9`
/// ([`check_many_labelled`] says how each grasp was decided). The answer does not depend on
/// `threads`.
pub fn check_many<W: ContactWrenches + ?Sized>(
    table: &W,
    grasps: &[Vec<usize>],
    closure: &ClosureSettings,
    threads: usize,
) -> Vec<Option<Real>> {
    check_many_labelled(table, grasps, closure, threads)
        .into_iter()
        .map(|c| c.quality)
        .collect()
}

/// [`check_many`], with what decided each grasp. In this order, the first that answers:
///
/// - a coordinate with no negative or no positive entry ([`ManyMethod::Coordinate`]);
/// - a direction `u` that refuted an earlier grasp of the same thread, with
///   `u · w_i < −1e-9·scale` for every row ([`ManyMethod::Separator`]): the origin is then
///   outside the hull by more than round-off, so every hull of the rows says "not force-closure";
/// - the small hull, built once ([`ManyMethod::SmallHull`]): not force-closure when its `Q` is
///   below the hull test's threshold by more than round-off, force-closure with its `Q` where it
///   serves the rows (2–12 dimensions, at most 64 rows, in general position, no facet's
///   hyperplane within `1e-9` of the origin, `Q` clear of the threshold), whose facets are
///   Qhull's to round-off;
/// - Qhull ([`ManyMethod::Qhull`]).
///
/// The closest facet of each hull that shows a grasp not force-closure, with the origin beyond it
/// by more than the separators' margin, becomes a direction to try on the grasps after it. The
/// quality of every grasp is independent of the order and of `threads` (a separator only answers
/// where every hull would say "not force-closure"); the label may not be, since each thread
/// learns its own directions.
pub fn check_many_labelled<W: ContactWrenches + ?Sized>(
    table: &W,
    grasps: &[Vec<usize>],
    closure: &ClosureSettings,
    threads: usize,
) -> Vec<ManyCheck> {
    let run = |part: &[Vec<usize>]| {
        let mut checker = ManyChecker::new(table, closure);
        part.iter().map(|g| checker.check(g)).collect::<Vec<_>>()
    };
    let threads = threads.clamp(1, grasps.len().div_ceil(MANY_PER_THREAD).max(1));
    if threads == 1 {
        return run(grasps);
    }
    let chunk = grasps.len().div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = grasps
            .chunks(chunk)
            .map(|part| s.spawn(move || run(part)))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| match h.join() {
                Ok(r) => r,
                Err(panic) => std::panic::resume_unwind(panic),
            })
            .collect()
    })
}

/// One thread's state in [`check_many_labelled`]: the rows' buffer and the directions learnt,
/// for callers that feed grasps as they come (the Python binding converts a chunk of grasps while
/// the threads decide the chunks before it). [`ManyChecker::check`] decides a grasp as
/// [`check_many_labelled`] does; its `Q` does not depend on the grasps checked before.
pub struct ManyChecker<'a, W: ?Sized> {
    table: &'a W,
    closure: &'a ClosureSettings,
    rows: Vec<Real>,
    separators: Separators,
}

impl<'a, W: ContactWrenches + ?Sized> ManyChecker<'a, W> {
    /// A checker of grasps of `table` under `closure`, with no direction learnt yet.
    pub fn new(table: &'a W, closure: &'a ClosureSettings) -> Self {
        ManyChecker {
            table,
            closure,
            rows: Vec::new(),
            separators: Separators::new(table.dim(), MANY_SEPARATORS),
        }
    }

    /// Decides one grasp (global indices into `Ω`), learning from it for the next.
    pub fn check(&mut self, grasp: &[usize]) -> ManyCheck {
        let d = self.table.dim();
        self.table.grasp_primitives_into(grasp, &mut self.rows);
        let w = Wrenches::new(&self.rows, d);
        let scale = wrench_scale(&self.rows);
        let not = |method| ManyCheck {
            quality: None,
            method,
        };
        if one_signed_coordinate(w) {
            return not(ManyMethod::Coordinate);
        }
        let limit = (self.closure.tolerance() - SEPARATION) * scale;
        if self.separators.separate(w, limit) || self.separators.find(w, limit) {
            return not(ManyMethod::Separator);
        }
        if let Some(h) = small_hull_steering(w, self.closure) {
            if let Some(q) = h.quality {
                if q < limit {
                    if let Some(k) = h.closest {
                        self.separators.keep(h.normal(k));
                    }
                    return not(ManyMethod::SmallHull);
                }
                if clearly_force_closure(&h, &self.rows, self.closure) {
                    return ManyCheck {
                        quality: Some(q),
                        method: ManyMethod::SmallHull,
                    };
                }
            }
        }
        let h = hull_analysis(w, self.closure);
        let fc = h.verdict.is_force_closure();
        if !fc {
            if let Some(f) = h.closest.and_then(|k| h.facets.get(k)) {
                self.separators.keep(&f.normal);
            }
        }
        ManyCheck {
            quality: h.quality.filter(|_| fc),
            method: ManyMethod::Qhull,
        }
    }
}

/// Whether some coordinate of the rows has no negative or no positive entry: the origin is then
/// not inside their hull (on its boundary at best), which is not force-closure.
fn one_signed_coordinate(w: Wrenches<'_>) -> bool {
    let Wrenches { rows, dim: d } = w;
    if rows.is_empty() {
        return false;
    }
    (0..d).any(|k| {
        let (mut pos, mut neg) = (false, false);
        for row in rows.chunks_exact(d) {
            pos |= row[k] > 0.0;
            neg |= row[k] < 0.0;
            if pos && neg {
                return false;
            }
        }
        true
    })
}

/// The LP test of a grasp whose hull analysis is `hull`, with the ray quality measured along the
/// normal of the hull's closest facet: the LP half of [`check_grasp`], and what
/// [`analyze`](super::analyze) reports beside the final grasp's hull.
pub(super) fn lp_beside_hull<W: ContactWrenches + ?Sized>(
    table: &W,
    grasp: &[usize],
    hull: &HullAnalysis,
    closure: &ClosureSettings,
) -> LpAnalysis {
    let direction = hull.closest.map(|k| hull.facets[k].normal.as_slice());
    lp_analysis(
        Wrenches::new(&table.grasp_primitives(grasp), table.dim()),
        direction,
        closure,
    )
}
