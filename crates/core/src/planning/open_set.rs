//! A*'s open set: a monotone bucket queue that pops the smallest key, and among equal keys
//! the latest push first.
//!
//! That order is `radix_heap::RadixHeapMap`'s (its bucket 0 is a stack, and redistributing
//! a bucket keeps push order), which the search used before, and it is part of the
//! answer: where two paths cost the same to the millimetre, the pop order decides which
//! parent a cell keeps, so every planner's route and every golden depend on it. The unit
//! tests replay random monotone sequences through both.
//!
//! Written here rather than taken from a crate because a radix heap moves each entry about
//! six times on its way down (2.2 M moves for 340 k pushes on the 1000² benchmark), while
//! A*'s keys arrive at most an edge or so ahead of the last pop. Here keys fall into a ring
//! of [`SLOTS`] buckets `2^shift` wide; a bucket is sorted (usually a handful of entries)
//! when it comes up and popped from its end, and what is pushed into it after that goes to
//! a binary heap beside it, so a coarse bucket holding a whole frontier stays O(log n) a
//! push. Keys beyond the ring wait in a list; when the ring runs dry, the median of the
//! recent pushes' distances ahead of their pop sets the next ring's width, so the queue
//! tunes itself to the cost scale, and a few far keys (edges through a prohibitive rate)
//! neither coarsen it nor are looked through at every refill. A ring made too wide (the
//! start cell itself at such a rate) is re-bucketed once its current bucket's heap fills.
//!
//! A key below the bucket being popped (an inconsistent heuristic) is popped next, in key
//! order; `radix_heap` panics there.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Buckets in the ring.
pub const SLOTS: usize = 4096;

/// Pushes whose distance ahead of the last pop sets the ring's width.
const RECENT: usize = 256;

/// The open set; `V` is what the search keeps with a key (a cell).
#[derive(Debug, Clone)]
pub struct OpenSet<V> {
    shift: u32,
    /// Bucket index (`key >> shift`) of ring slot 0.
    first: u64,
    /// Bucket index of `current`.
    at: u64,
    ring: Vec<Vec<(u64, V)>>,
    occupied: Vec<u64>,
    /// The bucket being popped, as it was taken from the ring: keys descending, equal keys
    /// in push order.
    current: Vec<(u64, V)>,
    /// Pushed into the current bucket after it was taken (all later than `current`'s), in a
    /// heap: a bucket that holds a large frontier stays O(log n) a push.
    late: BinaryHeap<Late<V>>,
    /// `late`'s length at which the ring's width is looked at again.
    retune_at: usize,
    pushes: u64,
    /// The last popped key, and how far ahead of it the last [`RECENT`] pushes since the
    /// first pop were: what sets the next ring's width.
    last: Option<u64>,
    sampled: usize,
    recent: [u64; RECENT],
    /// Pushed beyond the ring since the last refill.
    overflow: Vec<(u64, V)>,
    /// Left over from earlier refills (older than `overflow`), and its smallest key.
    far: Vec<(u64, V)>,
    far_lo: Option<u64>,
}

/// An entry of `late`: the heap's greatest is the smallest key, then the latest push.
#[derive(Debug, Clone, Copy)]
struct Late<V> {
    key: u64,
    seq: u64,
    value: V,
}

impl<V> PartialEq for Late<V> {
    fn eq(&self, other: &Self) -> bool {
        (self.key, self.seq) == (other.key, other.seq)
    }
}
impl<V> Eq for Late<V> {}
impl<V> PartialOrd for Late<V> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<V> Ord for Late<V> {
    fn cmp(&self, other: &Self) -> Ordering {
        other.key.cmp(&self.key).then(self.seq.cmp(&other.seq))
    }
}

impl<V: Copy> Default for OpenSet<V> {
    fn default() -> Self {
        Self::new()
    }
}

impl<V: Copy> OpenSet<V> {
    /// An empty open set.
    pub fn new() -> Self {
        Self {
            shift: 0,
            first: 0,
            at: 0,
            ring: (0..SLOTS).map(|_| Vec::new()).collect(),
            occupied: vec![0; SLOTS / 64],
            current: Vec::new(),
            late: BinaryHeap::new(),
            retune_at: SLOTS,
            pushes: 0,
            last: None,
            sampled: 0,
            recent: [0; RECENT],
            overflow: Vec::new(),
            far: Vec::new(),
            far_lo: None,
        }
    }

    /// Adds `value` with `key`.
    #[inline]
    pub fn push(&mut self, key: u64, value: V) {
        if let Some(last) = self.last {
            self.recent[self.sampled % RECENT] = key.saturating_sub(last);
            self.sampled += 1;
        }
        self.pushes += 1;
        let bucket = key >> self.shift;
        if bucket <= self.at {
            self.late.push(Late {
                key,
                seq: self.pushes,
                value,
            });
            if self.late.len() >= self.retune_at {
                self.retune();
            }
        } else if bucket - self.first < SLOTS as u64 {
            let slot = (bucket - self.first) as usize;
            self.occupied[slot / 64] |= 1 << (slot % 64);
            self.ring[slot].push((key, value));
        } else {
            self.overflow.push((key, value));
        }
    }

    /// Removes the entry with the smallest key (the latest pushed among equal keys).
    #[inline]
    pub fn pop(&mut self) -> Option<(u64, V)> {
        loop {
            match (self.current.last(), self.late.peek()) {
                // Of equal keys the late one was pushed after every entry of `current`.
                (Some(c), Some(l)) if l.key <= c.0 => return self.pop_late(),
                (Some(_), _) => {
                    let e = self.current.pop()?;
                    self.last = Some(e.0);
                    return Some(e);
                }
                (None, Some(_)) => return self.pop_late(),
                (None, None) => {}
            }
            let slot = match self.next_slot() {
                Some(slot) => slot,
                None => self.refill()?,
            };
            self.take(slot);
        }
    }

    /// Makes ring slot `slot` the current bucket.
    fn take(&mut self, slot: usize) {
        self.occupied[slot / 64] &= !(1 << (slot % 64));
        self.at = self.first + slot as u64;
        std::mem::swap(&mut self.current, &mut self.ring[slot]);
        // Stable: equal keys stay in push order, so the latest is popped first.
        self.current.sort_by_key(|e| std::cmp::Reverse(e.0));
    }

    /// When the current bucket has grown large (it was made wide for keys far apart, and the
    /// frontier now pushes close together), and the recent pushes call for buckets at least
    /// eight times narrower: every entry goes back through [`Self::refill`], each key's
    /// entries in push order, so the search goes on in fine buckets.
    fn retune(&mut self) {
        self.retune_at *= 2;
        if self.shift < 3 || self.fitting_shift(self.at << self.shift) + 3 > self.shift {
            return;
        }
        let mut late: Vec<Late<V>> = std::mem::take(&mut self.late).into_vec();
        late.sort_unstable_by_key(|l| l.seq);
        let mut waiting = std::mem::take(&mut self.current);
        waiting.extend(late.into_iter().map(|l| (l.key, l.value)));
        for slot in 0..SLOTS {
            waiting.append(&mut self.ring[slot]);
        }
        self.occupied.fill(0);
        waiting.append(&mut self.far);
        self.far_lo = None;
        waiting.append(&mut self.overflow);
        self.overflow = waiting;
        self.retune_at = SLOTS;
        if let Some(slot) = self.refill() {
            self.take(slot);
        }
    }

    /// The bucket width (as a shift) for a ring starting at `lo`, by the recent pushes.
    fn fitting_shift(&self, lo: u64) -> u32 {
        let mut recent = self.recent;
        let recent = &mut recent[..self.sampled.min(RECENT)];
        if recent.is_empty() {
            return self.shift;
        }
        shift_for(lo, recent)
    }

    fn pop_late(&mut self) -> Option<(u64, V)> {
        let l = self.late.pop()?;
        self.last = Some(l.key);
        Some((l.key, l.value))
    }

    /// The next occupied ring slot after `current`'s.
    fn next_slot(&self) -> Option<usize> {
        let from = (self.at - self.first) as usize + 1;
        if from >= SLOTS {
            return None;
        }
        let mut word = from / 64;
        let mut bits = self.occupied[word] & (!0u64 << (from % 64));
        loop {
            if bits != 0 {
                return Some(word * 64 + bits.trailing_zeros() as usize);
            }
            word += 1;
            bits = *self.occupied.get(word)?;
        }
    }

    /// Starts a new ring at the smallest waiting key, `2^shift` a bucket where the median of
    /// the recent pushes' distances ahead of their pop is a quarter of the ring or less (a
    /// median, so that a few far keys — edges through a prohibitive rate — do not make
    /// every bucket coarse), and moves into it every waiting entry that fits, older first;
    /// returns the first slot, or `None` when nothing is left. Keys that do not fit wait in
    /// `far`, which is looked through again only once its smallest key fits.
    fn refill(&mut self) -> Option<usize> {
        let newest = self.overflow.iter().map(|e| e.0).min();
        let lo = match (newest, self.far_lo) {
            (Some(a), Some(b)) => a.min(b),
            (a, b) => a.or(b)?,
        };
        // Before any pop there is no distance ahead to go by: the waiting keys' own spread.
        let shift = if self.sampled == 0 {
            let mut distances: Vec<u64> = self.far.iter().chain(&self.overflow).map(|e| e.0 - lo).collect();
            shift_for(lo, &mut distances)
        } else {
            self.fitting_shift(lo)
        };
        self.shift = shift;
        self.first = lo >> shift;
        let first = self.first;
        let (ring, occupied) = (&mut self.ring, &mut self.occupied);
        let mut place = |key: u64, value: V| {
            let bucket = key >> shift;
            let fits = bucket - first < SLOTS as u64;
            if fits {
                let slot = (bucket - first) as usize;
                occupied[slot / 64] |= 1 << (slot % 64);
                ring[slot].push((key, value));
            }
            fits
        };
        if self.far_lo.is_some_and(|k| (k >> shift) - first < SLOTS as u64) {
            self.far.retain(|&(key, value)| !place(key, value));
            self.far_lo = self.far.iter().map(|e| e.0).min();
        }
        for (key, value) in self.overflow.drain(..) {
            if !place(key, value) {
                self.far.push((key, value));
                self.far_lo = Some(self.far_lo.map_or(key, |k| k.min(key)));
            }
        }
        Some(0)
    }
}

/// The narrowest buckets (as a shift) for a ring starting at `lo` in which the median of
/// `distances` (ahead of `lo`, reordered here) is a quarter of the ring or less.
fn shift_for(lo: u64, distances: &mut [u64]) -> u32 {
    let middle = distances.len() / 2;
    let median = distances.select_nth_unstable(middle).1;
    let mut shift = 0;
    while (lo.saturating_add(*median) >> shift) - (lo >> shift) >= SLOTS as u64 / 4 {
        shift += 1;
    }
    shift
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::rng::{Purpose, stream, uniform};
    use std::cmp::Reverse;

    /// Replays pushes and pops through both queues: every push is at least the last
    /// popped key, as in A* with a consistent heuristic; one push in a hundred lands `far`
    /// beyond the rest (an edge through a prohibitive rate). With `wide`, the search starts
    /// as at a start cell of prohibitive rate: one key, popped, three pushed `far` ahead of
    /// it, one of them popped. Returns the bucket width (shift) before the final drain.
    fn replay(seed: u64, ops: usize, spread: f64, ties: u64, far: u64, wide: bool) -> u32 {
        let mut rng = stream(seed, Purpose::Generator);
        let mut ours = OpenSet::new();
        let mut theirs = radix_heap::RadixHeapMap::new();
        let pop_theirs = |q: &mut radix_heap::RadixHeapMap<Reverse<u64>, u32>| q.pop().map(|(Reverse(k), v)| (k, v));
        let mut last = 0u64;
        if wide {
            ours.push(0, u32::MAX);
            theirs.push(Reverse(0), u32::MAX);
            assert_eq!(ours.pop(), pop_theirs(&mut theirs));
            for k in 1..4 {
                ours.push(far + k, u32::MAX - k as u32);
                theirs.push(Reverse(far + k), u32::MAX - k as u32);
            }
            let first = ours.pop();
            assert_eq!(first, pop_theirs(&mut theirs));
            last = first.map_or(0, |e| e.0);
        }
        for n in 0..ops as u32 {
            if uniform(&mut rng) < 0.55 {
                let near = (uniform(&mut rng) * spread) as u64 / ties * ties;
                let key = last + near + if uniform(&mut rng) < 0.01 { far } else { 0 };
                ours.push(key, n);
                theirs.push(Reverse(key), n);
            } else {
                let a = ours.pop();
                let b = pop_theirs(&mut theirs);
                assert_eq!(a, b, "seed {seed}, op {n}");
                if let Some((k, _)) = a {
                    last = k;
                }
            }
        }
        let shift = ours.shift;
        while let Some(b) = theirs.pop() {
            assert_eq!(ours.pop(), Some((b.0.0, b.1)));
        }
        assert_eq!(ours.pop(), None);
        shift
    }

    #[test]
    fn pops_in_radix_heap_order() {
        // Spreads from below one slot to far beyond the ring; ties from none to many; far
        // keys none, one ring ahead, and far enough to wait through many refills.
        for (seed, spread, ties, far) in [
            (1, 3.0, 1, 0),
            (2, 5e3, 1, 0),
            (3, 1e6, 1, 0),
            (4, 1e6, 1000, 0),
            (5, 1e12, 1, 0),
            (6, 50.0, 7, 0),
            (7, 1e6, 1, 1 << 40),
            (8, 5e3, 1, 1 << 24),
            (9, 1e6, 1000, 5_000_000),
            (10, 3.0, 1, 1 << 50),
        ] {
            replay(seed, 20_000, spread, ties, far, false);
        }
    }

    #[test]
    fn a_wide_first_ring_is_narrowed_once_its_bucket_fills() {
        // The first distances ahead are 2^40 (a start cell at a prohibitive rate), so the
        // second ring's buckets are about 2^30 wide; the frontier then pushes within 10^6.
        for (seed, ties) in [(11, 1), (12, 1000)] {
            let shift = replay(seed, 100_000, 1e6, ties, 1 << 40, true);
            assert!(shift < 16, "the ring was not narrowed: shift {shift}");
        }
    }

    #[test]
    fn a_key_below_the_current_bucket_is_popped_next() {
        let mut q = OpenSet::new();
        q.push(100, 'a');
        q.push(300, 'b');
        assert_eq!(q.pop(), Some((100, 'a')));
        q.push(50, 'c');
        assert_eq!(q.pop(), Some((50, 'c')));
        assert_eq!(q.pop(), Some((300, 'b')));
        assert_eq!(q.pop(), None);
    }

    #[test]
    fn keys_near_the_top_of_the_range() {
        let mut q = OpenSet::new();
        for (k, v) in [(u64::MAX, 1), (u64::MAX - 1, 2), (0, 3), (u64::MAX, 4)] {
            q.push(k, v);
        }
        let popped: Vec<_> = std::iter::from_fn(|| q.pop()).collect();
        assert_eq!(popped, [(0, 3), (u64::MAX - 1, 2), (u64::MAX, 4), (u64::MAX, 1)]);
    }
}
