//! Candidates decided ahead of their turn, on a second thread (`docs/regions.md` §4.7).
//!
//! A region search's explorations and climbs score one candidate after another, and most of
//! the time the next candidates do not depend on how the current one fares: random grasps are
//! drawn from a stream of their own, and a climb's move that is not kept leaves the climb where
//! it was, so its next moves are drawn from the same state. Past the witnesses, what scoring
//! finds depends on the grasp alone (`search::Scorer::decide`). So the next candidates can be decided
//! while the current one is, and each committed in its turn (`search::Scorer::key_with`), with the
//! witnesses asked as they are then and the counts kept as if it were decided then: the
//! search's course, its answer and its counts do not depend on whether, or on which thread, a
//! grasp was decided ahead. This module holds the sharing alone, for any decision `D`
//! (`search::Decided`), made by any decider the search gives it.

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::Scope;

/// The grasps the search expects to score next, decided ahead: at most this many at a time.
pub(super) const DEPTH: usize = 2;

/// What the two threads share.
struct State<D> {
    /// Grasps to decide, the earliest turn first.
    queue: VecDeque<Vec<usize>>,
    /// The grasp the other thread is deciding.
    working: Option<Vec<usize>>,
    /// Grasps decided and not yet taken.
    answers: Vec<(Vec<usize>, D)>,
    /// The search has ended.
    closed: bool,
}

struct Shared<D> {
    state: Mutex<State<D>>,
    /// Signalled when the queue, the answers or `closed` change.
    changed: Condvar,
}

impl<D> Shared<D> {
    fn lock(&self) -> MutexGuard<'_, State<D>> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// The other thread of a region search, which decides the grasps the search expects to score
/// next; it ends when this is dropped.
pub(super) struct Ahead<D> {
    shared: Arc<Shared<D>>,
}

impl<D> Drop for Ahead<D> {
    fn drop(&mut self) {
        self.shared.lock().closed = true;
        self.shared.changed.notify_all();
    }
}

/// Marks the other thread's end, so that a search waiting for a grasp it was deciding when it
/// panicked decides that grasp itself (the scope reports the panic when it ends).
struct Ended<'s, D>(&'s Shared<D>);

impl<D> Drop for Ended<'_, D> {
    fn drop(&mut self) {
        let mut state = self.0.lock();
        state.working = None;
        state.closed = true;
        drop(state);
        self.0.changed.notify_all();
    }
}

impl<D: Send> Ahead<D> {
    /// Starts the other thread in `scope`, deciding with the decider that `decider` makes there
    /// (a scorer of its own on the search's model and settings).
    pub(super) fn spawn<'scope, F, G>(scope: &'scope Scope<'scope, '_>, decider: F) -> Ahead<D>
    where
        D: 'scope,
        F: FnOnce() -> G + Send + 'scope,
        G: FnMut(&[usize]) -> D,
    {
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                queue: VecDeque::new(),
                working: None,
                answers: Vec::new(),
                closed: false,
            }),
            changed: Condvar::new(),
        });
        let theirs = Arc::clone(&shared);
        scope.spawn(move || {
            let _ended = Ended(&theirs);
            let mut decide = decider();
            let mut state = theirs.lock();
            while !state.closed {
                let Some(grasp) = state.queue.pop_front() else {
                    state = theirs
                        .changed
                        .wait(state)
                        .unwrap_or_else(PoisonError::into_inner);
                    continue;
                };
                state.working = Some(grasp.clone());
                drop(state);
                let decided = decide(&grasp);
                state = theirs.lock();
                state.working = None;
                state.answers.push((grasp, decided));
                theirs.changed.notify_all();
            }
        });
        Ahead { shared }
    }

    /// Sets the grasps to decide ahead: `next`, in the order the search will score them after
    /// `current`. Grasps decided or being decided are not asked again; answers for any other
    /// grasp than `current` and `next` are dropped.
    pub(super) fn plan(&self, current: &[usize], next: Vec<Vec<usize>>) {
        let mut state = self.shared.lock();
        state
            .answers
            .retain(|(g, _)| g == current || next.contains(g));
        let State {
            queue,
            working,
            answers,
            ..
        } = &mut *state;
        queue.clear();
        for g in next {
            if working.as_ref() != Some(&g) && !answers.iter().any(|(a, _)| *a == g) {
                queue.push_back(g);
            }
        }
        drop(state);
        self.shared.changed.notify_all();
    }

    /// The decision of `grasp` made ahead, if it was or is being made: while the other thread
    /// decides it, this thread decides the grasps queued after it with `decide`. `None` when it
    /// was not asked ahead (then the caller decides it).
    pub(super) fn take(&self, grasp: &[usize], decide: &mut dyn FnMut(&[usize]) -> D) -> Option<D> {
        let mut state = self.shared.lock();
        loop {
            if let Some(i) = state.answers.iter().position(|(g, _)| g == grasp) {
                return Some(state.answers.swap_remove(i).1);
            }
            if state.working.as_deref() != Some(grasp) {
                // Not asked, or still queued: decided here, and taken off the queue.
                state.queue.retain(|g| g != grasp);
                return None;
            }
            match state.queue.pop_front() {
                Some(next) => {
                    drop(state);
                    let decided = decide(&next);
                    state = self.shared.lock();
                    state.answers.push((next, decided));
                }
                None => {
                    state = self
                        .shared
                        .changed
                        .wait(state)
                        .unwrap_or_else(PoisonError::into_inner);
                }
            }
        }
    }
}
