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
//! of [`SLOTS`] buckets `2^shift` wide; a bucket is sorted (a handful of entries) when it
//! comes up and popped from its end. Keys beyond the ring wait in an overflow list, and
//! when the ring runs dry the overflow's spread sets the next ring's width (a quarter of
//! the spread or more), so the queue tunes itself to the cost scale.
//!
//! A key below the bucket being popped (an inconsistent heuristic) joins that bucket in
//! order and is popped next; `radix_heap` panics there.

/// Buckets in the ring.
pub const SLOTS: usize = 4096;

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
    /// The bucket being popped: keys descending, equal keys in push order.
    current: Vec<(u64, V)>,
    overflow: Vec<(u64, V)>,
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
            overflow: Vec::new(),
        }
    }

    /// Adds `value` with `key`.
    #[inline]
    pub fn push(&mut self, key: u64, value: V) {
        let bucket = key >> self.shift;
        if bucket <= self.at {
            let at = self.current.partition_point(|e| e.0 >= key);
            self.current.insert(at, (key, value));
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
            if let Some(e) = self.current.pop() {
                return Some(e);
            }
            let slot = match self.next_slot() {
                Some(slot) => slot,
                None => self.refill()?,
            };
            self.occupied[slot / 64] &= !(1 << (slot % 64));
            self.at = self.first + slot as u64;
            std::mem::swap(&mut self.current, &mut self.ring[slot]);
            // Stable: equal keys stay in push order, so the latest is popped first.
            self.current.sort_by_key(|e| std::cmp::Reverse(e.0));
        }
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

    /// Starts a new ring at the overflow's smallest key, as wide as a quarter of the
    /// overflow's spread or more, and moves into it every entry that fits (in push
    /// order); returns the first slot, or `None` when nothing is left.
    fn refill(&mut self) -> Option<usize> {
        let lo = self.overflow.iter().map(|e| e.0).min()?;
        let hi = self.overflow.iter().map(|e| e.0).max().unwrap_or(lo);
        let mut shift = 0;
        while (hi >> shift) - (lo >> shift) >= 4 * SLOTS as u64 {
            shift += 1;
        }
        self.shift = shift;
        self.first = lo >> shift;
        let first = self.first;
        let (ring, occupied) = (&mut self.ring, &mut self.occupied);
        self.overflow.retain(|&(key, value)| {
            let bucket = key >> shift;
            let fits = bucket - first < SLOTS as u64;
            if fits {
                let slot = (bucket - first) as usize;
                occupied[slot / 64] |= 1 << (slot % 64);
                ring[slot].push((key, value));
            }
            !fits
        });
        Some(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::rng::{Purpose, stream, uniform};
    use std::cmp::Reverse;

    /// Replays pushes and pops through both queues: every push is at least the last
    /// popped key, as in A* with a consistent heuristic.
    fn replay(seed: u64, ops: usize, spread: f64, ties: u64) {
        let mut rng = stream(seed, Purpose::Generator);
        let mut ours = OpenSet::new();
        let mut theirs = radix_heap::RadixHeapMap::new();
        let mut last = 0u64;
        for n in 0..ops as u32 {
            if uniform(&mut rng) < 0.55 {
                let key = last + (uniform(&mut rng) * spread) as u64 / ties * ties;
                ours.push(key, n);
                theirs.push(Reverse(key), n);
            } else {
                let a = ours.pop();
                let b = theirs.pop().map(|(Reverse(k), v)| (k, v));
                assert_eq!(a, b, "seed {seed}, op {n}");
                if let Some((k, _)) = a {
                    last = k;
                }
            }
        }
        while let Some(b) = theirs.pop() {
            assert_eq!(ours.pop(), Some((b.0.0, b.1)));
        }
        assert_eq!(ours.pop(), None);
    }

    #[test]
    fn pops_in_radix_heap_order() {
        // Spreads from below one slot to far beyond the ring; ties from none to many.
        for (seed, spread, ties) in [
            (1, 3.0, 1),
            (2, 5e3, 1),
            (3, 1e6, 1),
            (4, 1e6, 1000),
            (5, 1e12, 1),
            (6, 50.0, 7),
        ] {
            replay(seed, 20_000, spread, ties);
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
