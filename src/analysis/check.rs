//! A given grasp: contacts written `BODY:INDEX`, and the grasp decided by the hull and by LP.

use crate::closure::{
    hull_analysis, lp_analysis, quick_closure, ClosureSettings, HullAnalysis, LpAnalysis,
    QuickClosure, Wrenches,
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

/// The hull test of many grasps at once (global indices into `Ω`, each as [`check_grasp`] takes
/// it), on up to `threads` threads: `Q` of each force-closure grasp, `None` for the others. The
/// verdict is [`check_grasp`]'s hull verdict; `Q` is its hull's to a relative `1e-9`. One build of
/// the small hull ([`quick_closure`]) decides what it can: a grasp it shows not force-closure, as
/// the hull would, and a force-closure grasp it serves (2–12 dimensions, at most 64 rows, in
/// general position, the origin clear of every facet's hyperplane), whose facets are Qhull's to
/// round-off; Qhull decides the rest. Each grasp is decided on its own, so the answer does not
/// depend on `threads`.
pub fn check_many(
    table: &WrenchTable,
    grasps: &[Vec<usize>],
    closure: &ClosureSettings,
    threads: usize,
) -> Vec<Option<Real>> {
    let one = |g: &Vec<usize>| {
        let w = table.grasp_primitives(g);
        match quick_closure(Wrenches::new(&w, table.dim()), closure) {
            QuickClosure::NotForceClosure => None,
            QuickClosure::ForceClosure(q) => Some(q),
            _ => {
                let h = hull_analysis(Wrenches::new(&w, table.dim()), closure);
                h.quality.filter(|_| h.verdict.is_force_closure())
            }
        }
    };
    let threads = threads.clamp(1, grasps.len().div_ceil(MANY_PER_THREAD).max(1));
    if threads == 1 {
        return grasps.iter().map(one).collect();
    }
    let chunk = grasps.len().div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = grasps
            .chunks(chunk)
            .map(|part| s.spawn(move || part.iter().map(one).collect::<Vec<_>>()))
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

/// The LP test of a grasp whose hull analysis is `hull`, with the ray quality measured along the
/// normal of the hull's closest facet: the LP half of [`check_grasp`], and what [`analyze`]
/// reports beside the final grasp's hull.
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
