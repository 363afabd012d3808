//! The queue of bad triangles `Q_t` (Appendix A), in three orders.
//!
//! Entries name a triangle by its slot *and* its three vertices: a slot may be reused by a
//! different triangle before its entry comes up, and such an entry is stale.

use crate::mesh::{TriId, VertexId};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

/// The order in which bad triangles are split (Appendix A, Fig. A.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum QueueOrder {
    /// First in, first out.
    Fifo,
    /// Worst circumradius-to-shortest-edge ratio first (a binary heap).
    Heap,
    /// The 64 FIFO queues of Appendix A: one for good-quality triangles (ratio at most 0.8,
    /// angles above about 39°) that are only too large, the other 63 by ratio interval on a
    /// log scale (skinny and too-large triangles alike), the worst nonempty queue first.
    #[default]
    Buckets,
    /// Triangle 1.6's order: the triangles with the shortest shortest edge first (queues by
    /// the square of that length on a √2 scale, FIFO within each), beyond the paper.
    Shortest,
}

/// A bad triangle waiting to be split.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BadTri {
    pub tri: TriId,
    pub v: [VertexId; 3],
    /// Circumradius-to-shortest-edge ratio; its priority.
    pub ratio: f64,
    /// True if the triangle is queued only for its size.
    pub too_large_only: bool,
    /// True if the triangle meets the chosen bound and is queued only for the stronger
    /// interior bound of §7.2 (its splits are guarded).
    pub soft: bool,
    /// The length of its shortest edge (the key of [`QueueOrder::Shortest`]).
    pub shortest: f64,
}

/// An entry of the heap order (worst ratio first, then oldest).
#[derive(Clone, Debug)]
pub struct HeapEntry {
    ratio: f64,
    seq: u64,
    item: BadTri,
}
impl PartialEq for HeapEntry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for HeapEntry {}
impl PartialOrd for HeapEntry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for HeapEntry {
    fn cmp(&self, o: &Self) -> Ordering {
        // Larger ratio first; among equals, older first (smaller seq is "greater").
        self.ratio
            .total_cmp(&o.ratio)
            .then_with(|| o.seq.cmp(&self.seq))
    }
}

/// Number of FIFO queues of the bucket order (Appendix A): 64 in all.
pub const BUCKETS: usize = 64;

/// Ratios at or below this share bucket 0, the queue of good-quality triangles (Appendix A:
/// "roughly smaller than 0.8, corresponding to a minimum angle of about 39°").
pub const GOOD_RATIO: f64 = 0.8;

/// The queue of a circumradius-to-shortest-edge ratio: 0 for good quality (at most
/// [`GOOD_RATIO`]), then 1..=63 by ratio, each spanning a factor of 2^(1/4); bucket 63 starts
/// at a ratio of about 3.5e4 (angles below ~1e-3°) and holds the worst.
pub fn bucket_of(ratio: f64) -> usize {
    if ratio.is_nan() || ratio <= GOOD_RATIO {
        return 0;
    }
    if !ratio.is_finite() {
        return BUCKETS - 1;
    }
    let b = 1 + ((ratio / GOOD_RATIO).log2() * 4.0) as usize;
    b.min(BUCKETS - 1)
}

/// The queue of a shortest edge in Triangle's order: ⌊log_√2 (length²)⌋, smallest first.
fn shortest_key(len: f64) -> i64 {
    if len.is_nan() || len <= 0.0 || !len.is_finite() {
        return i64::MIN;
    }
    if !len.is_normal() {
        return (4.0 * len.log2()).floor() as i64;
    }
    // ⌊4 log2 len⌋ from the bits: 4·exponent plus the quarter-octave of the mantissa
    // (m in [1, 2) against 2^(1/4), 2^(1/2), 2^(3/4)), without a call to log2.
    let bits = len.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    const Q: [f64; 3] = [
        1.189_207_115_002_721, // 2^(1/4)
        std::f64::consts::SQRT_2,
        1.681_792_830_507_429, // 2^(3/4)
    ];
    4 * e + Q.iter().filter(|&&q| m >= q).count() as i64
}

#[derive(Clone, Debug)]
pub enum TriQueue {
    Fifo(VecDeque<BadTri>),
    Heap(BinaryHeap<HeapEntry>, u64),
    Buckets {
        queues: Box<[VecDeque<BadTri>; BUCKETS]>,
        /// Bit b is set when queue b is nonempty.
        mask: u64,
    },
    Shortest(Box<ShortestQueue>),
}

/// The first bucket index of [`ShortestQueue`]: keys (⌊4 log2 length⌋) from `-KEY_OFFSET`
/// (below the smallest subnormal's) up; degenerate lengths share bucket 0.
const KEY_OFFSET: i64 = 4 * 1075 + 4;
/// Buckets of [`ShortestQueue`]: every key of a finite positive length.
const KEYS: usize = (KEY_OFFSET + 4 * 1024 + 4) as usize;
const WORDS: usize = KEYS.div_ceil(64);

/// Triangle's order as an array of FIFO buckets by ⌊4 log2 length⌋ with a two-level bitmask
/// of the nonempty ones: push and pop in constant time. As in Triangle (`enqueuebadtri`,
/// its pool of `badtriang` records), every bucket is a singly linked list through one pool of
/// entries with a free list: the memory touched is the most entries queued at once, where a
/// buffer per bucket kept every bucket's largest size (the buckets refinement passes through,
/// finer and finer, each grew its own: 15% of the page faults of a 10,000-vertex polygon).
#[derive(Debug)]
pub struct ShortestQueue {
    /// The first and last entry of each bucket ([`NIL`] when empty).
    head: Vec<u32>,
    tail: Vec<u32>,
    /// Entries: the queued triangle and the next entry of its bucket (or of the free list).
    pool: Vec<(BadTri, u32)>,
    /// The first free entry of the pool ([`NIL`] if none).
    free: u32,
    /// Bit `k % 64` of word `k / 64`: bucket `k` is nonempty.
    words: Vec<u64>,
    /// Bit `w % 64` of `top[w / 64]`: word `w` is nonzero.
    top: Vec<u64>,
    len: usize,
}

/// No entry.
const NIL: u32 = u32::MAX;

/// A copy holds the entries queued, not the pool's free ones (the timeline keeps copies of
/// the refiner as checkpoints, and the pool is as large as the queue ever was).
impl Clone for ShortestQueue {
    fn clone(&self) -> Self {
        let mut q = ShortestQueue::default();
        for item in self.iter() {
            q.push(*item);
        }
        q
    }
}

impl Default for ShortestQueue {
    fn default() -> Self {
        ShortestQueue {
            head: vec![NIL; KEYS],
            tail: vec![NIL; KEYS],
            pool: Vec::new(),
            free: NIL,
            words: vec![0; WORDS],
            top: vec![0; WORDS.div_ceil(64)],
            len: 0,
        }
    }
}

impl ShortestQueue {
    fn index(len: f64) -> usize {
        let k = shortest_key(len);
        if k == i64::MIN {
            0
        } else {
            (k + KEY_OFFSET).clamp(1, KEYS as i64 - 1) as usize
        }
    }

    fn push(&mut self, item: BadTri) {
        let k = Self::index(item.shortest);
        let e = if self.free != NIL {
            let e = self.free;
            self.free = self.pool[e as usize].1;
            self.pool[e as usize] = (item, NIL);
            e
        } else {
            // 2^32 - 1 entries queued at once (a dead triangle's entry stays until popped)
            // would be 170 GB of pool: memory runs out long before the index does.
            let e = u32::try_from(self.pool.len()).expect("a queue of under 2^32 triangles");
            assert!(e != NIL, "a queue of under 2^32 triangles");
            self.pool.push((item, NIL));
            e
        };
        match self.tail[k] {
            NIL => self.head[k] = e,
            t => self.pool[t as usize].1 = e,
        }
        self.tail[k] = e;
        self.len += 1;
        self.words[k / 64] |= 1 << (k % 64);
        self.top[k / 4096] |= 1 << ((k / 64) % 64);
    }

    fn first(&self) -> Option<usize> {
        let (t, &bits) = self.top.iter().enumerate().find(|(_, b)| **b != 0)?;
        let w = t * 64 + bits.trailing_zeros() as usize;
        Some(w * 64 + self.words[w].trailing_zeros() as usize)
    }

    fn pop(&mut self) -> Option<BadTri> {
        let k = self.first()?;
        let e = self.head[k];
        let (item, next) = self.pool[e as usize];
        self.head[k] = next;
        self.pool[e as usize].1 = self.free;
        self.free = e;
        if next == NIL {
            self.tail[k] = NIL;
            self.words[k / 64] &= !(1 << (k % 64));
            if self.words[k / 64] == 0 {
                self.top[k / 4096] &= !(1 << ((k / 64) % 64));
            }
        }
        self.len -= 1;
        Some(item)
    }

    /// The entries in the order they would be popped.
    fn iter(&self) -> impl Iterator<Item = &BadTri> + '_ {
        self.head.iter().flat_map(move |&h| {
            std::iter::successors((h != NIL).then_some(h), move |&e| {
                let n = self.pool[e as usize].1;
                (n != NIL).then_some(n)
            })
            .map(move |e| &self.pool[e as usize].0)
        })
    }
}

impl TriQueue {
    pub fn new(order: QueueOrder) -> Self {
        match order {
            QueueOrder::Fifo => TriQueue::Fifo(VecDeque::new()),
            QueueOrder::Heap => TriQueue::Heap(BinaryHeap::new(), 0),
            QueueOrder::Buckets => TriQueue::Buckets {
                queues: Box::new(std::array::from_fn(|_| VecDeque::new())),
                mask: 0,
            },
            QueueOrder::Shortest => TriQueue::Shortest(Default::default()),
        }
    }

    pub fn push(&mut self, item: BadTri) {
        match self {
            TriQueue::Fifo(q) => q.push_back(item),
            TriQueue::Heap(h, seq) => {
                *seq += 1;
                // Size-only triangles go after every skinny one.
                let ratio = if item.too_large_only {
                    -1.0
                } else {
                    item.ratio
                };
                h.push(HeapEntry {
                    ratio,
                    seq: *seq,
                    item,
                })
            }
            TriQueue::Buckets { queues, mask } => {
                let b = bucket_of(item.ratio);
                queues[b].push_back(item);
                *mask |= 1u64 << b;
            }
            TriQueue::Shortest(q) => q.push(item),
        }
    }

    pub fn pop(&mut self) -> Option<BadTri> {
        match self {
            TriQueue::Fifo(q) => q.pop_front(),
            TriQueue::Heap(h, _) => h.pop().map(|e| e.item),
            TriQueue::Buckets { queues, mask } => {
                if *mask == 0 {
                    return None;
                }
                let b = 63 - mask.leading_zeros() as usize;
                let item = queues[b].pop_front();
                if queues[b].is_empty() {
                    *mask &= !(1u64 << b);
                }
                item
            }
            TriQueue::Shortest(q) => q.pop(),
        }
    }

    pub fn len(&self) -> usize {
        match self {
            TriQueue::Fifo(q) => q.len(),
            TriQueue::Heap(h, _) => h.len(),
            TriQueue::Buckets { queues, .. } => queues.iter().map(|q| q.len()).sum::<usize>(),
            TriQueue::Shortest(q) => q.len,
        }
    }

    pub fn is_empty(&self) -> bool {
        if let TriQueue::Shortest(q) = self {
            return q.len == 0;
        }
        self.len() == 0
    }

    /// The entries in the order they would be popped (for display).
    pub fn snapshot(&self) -> Vec<BadTri> {
        match self {
            TriQueue::Fifo(q) => q.iter().copied().collect(),
            TriQueue::Heap(h, _) => {
                let mut v: Vec<HeapEntry> = h.iter().cloned().collect();
                v.sort_by(|a, b| b.cmp(a));
                v.into_iter().map(|e| e.item).collect()
            }
            TriQueue::Buckets { queues, .. } => queues
                .iter()
                .rev()
                .flat_map(|q| q.iter().copied())
                .collect(),
            TriQueue::Shortest(q) => q.iter().copied().collect(),
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn shortest_key_is_four_log2() {
        let mut x = 1e-300_f64;
        while x < 1e300 {
            for f in [1.0, 1.1, 1.2, 1.3, 1.5, 1.7, 1.9] {
                let len = x * f;
                let exact = 4.0 * len.log2();
                let got = shortest_key(len);
                // ⌊4 log2 len⌋, up to rounding right at a quarter-octave boundary.
                assert!(
                    got == exact.floor() as i64 || (exact - exact.round()).abs() < 1e-9,
                    "{len}: {got} vs {exact}"
                );
            }
            x *= 3.7;
        }
        assert_eq!(shortest_key(1.0), 0);
        assert_eq!(shortest_key(2.0), 4);
        assert_eq!(shortest_key(0.5), -4);
        assert_eq!(shortest_key(1.5), 2);
        assert_eq!(shortest_key(1.18), 0);
        assert_eq!(shortest_key(1.19), 1);
    }

    fn bt(ratio: f64, id: u32) -> BadTri {
        BadTri {
            tri: TriId(id),
            v: [VertexId(id), VertexId(id + 1), VertexId(id + 2)],
            ratio,
            too_large_only: false,
            soft: false,
            shortest: 1.0,
        }
    }

    #[test]
    fn buckets_pop_worst_first_and_fifo_within_a_bucket() {
        let mut q = TriQueue::new(QueueOrder::Buckets);
        q.push(bt(1.5, 1));
        q.push(bt(10.0, 2));
        q.push(bt(1.5, 3));
        q.push(BadTri {
            too_large_only: true,
            soft: false,
            ..bt(0.6, 4)
        });
        q.push(bt(3.0, 5));
        // Too large, but not of good quality: queued by its ratio (Appendix A).
        q.push(BadTri {
            too_large_only: true,
            soft: false,
            ..bt(2.0, 6)
        });
        let order: Vec<u32> = std::iter::from_fn(|| q.pop()).map(|b| b.tri.0).collect();
        assert_eq!(order, vec![2, 5, 6, 1, 3, 4]);
    }

    /// The bucket array pops in the order of a map of FIFO queues keyed by ⌊4 log2 length⌋
    /// (degenerate lengths first), pushes and pops interleaved.
    /// A copy of the shortest-edge queue holds only its queued entries and pops as it does.
    #[test]
    fn shortest_copy_is_compact_and_pops_alike() {
        let mut q = TriQueue::new(QueueOrder::Shortest);
        for id in 0..300u32 {
            let shortest = [1.0, 0.01, 3.0, 0.5, 1e-6][id as usize % 5] * (1.0 + id as f64 / 1e3);
            q.push(BadTri {
                shortest,
                ..bt(1.0, id)
            });
        }
        for _ in 0..200 {
            q.pop();
        }
        let mut copy = q.clone();
        if let (TriQueue::Shortest(a), TriQueue::Shortest(b)) = (&q, &copy) {
            assert_eq!((a.len, b.len), (100, 100));
            assert_eq!(a.pool.len(), 300, "the original keeps its free entries");
            assert_eq!(b.pool.len(), 100, "the copy holds only the queued entries");
        }
        assert_eq!(copy.snapshot(), q.snapshot());
        // Both go on alike, the copy's free list starting empty.
        for id in 300..340u32 {
            let t = BadTri {
                shortest: 0.02 * id as f64,
                ..bt(1.0, id)
            };
            q.push(t);
            copy.push(t);
        }
        loop {
            let (a, b) = (q.pop(), copy.pop());
            assert_eq!(a, b);
            if a.is_none() {
                break;
            }
        }
    }

    #[test]
    fn shortest_pops_like_a_map_of_fifo_queues() {
        let mut q = TriQueue::new(QueueOrder::Shortest);
        let mut model: std::collections::BTreeMap<i64, VecDeque<u32>> = Default::default();
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut popped = Vec::new();
        let mut expected = Vec::new();
        for id in 0..20_000u32 {
            if rnd() % 3 == 0 {
                let got = q.pop().map(|b| b.tri.0);
                let want = model.first_entry().map(|mut e| {
                    let v = e.get_mut().pop_front().expect("a nonempty bucket");
                    if e.get().is_empty() {
                        e.remove();
                    }
                    v
                });
                popped.push(got);
                expected.push(want);
                continue;
            }
            let len = match rnd() % 50 {
                0 => 0.0,
                1 => f64::NAN,
                2 => 1e-310,
                3 => 1e300,
                _ => f64::from_bits(rnd() % (1 << 62)).max(1e-12) * (rnd() % 7 + 1) as f64,
            };
            q.push(BadTri {
                shortest: len,
                ..bt(1.0, id)
            });
            model.entry(shortest_key(len)).or_default().push_back(id);
            assert_eq!(q.len(), model.values().map(|x| x.len()).sum::<usize>());
        }
        let snap: Vec<u32> = q.snapshot().iter().map(|b| b.tri.0).collect();
        let want: Vec<u32> = model.values().flat_map(|x| x.iter().copied()).collect();
        assert_eq!(snap, want, "snapshot in pop order");
        while let Some(b) = q.pop() {
            popped.push(Some(b.tri.0));
        }
        expected.extend(want.into_iter().map(Some));
        assert_eq!(popped, expected);
        assert!(q.is_empty());
    }

    #[test]
    fn heap_and_fifo_orders() {
        let mut h = TriQueue::new(QueueOrder::Heap);
        let mut f = TriQueue::new(QueueOrder::Fifo);
        for (i, r) in [2.0, 5.0, 1.0, 5.0].iter().enumerate() {
            h.push(bt(*r, i as u32));
            f.push(bt(*r, i as u32));
        }
        assert_eq!(
            h.snapshot().iter().map(|b| b.tri.0).collect::<Vec<_>>(),
            vec![1, 3, 0, 2]
        );
        let hp: Vec<u32> = std::iter::from_fn(|| h.pop()).map(|b| b.tri.0).collect();
        assert_eq!(hp, vec![1, 3, 0, 2]);
        let fp: Vec<u32> = std::iter::from_fn(|| f.pop()).map(|b| b.tri.0).collect();
        assert_eq!(fp, vec![0, 1, 2, 3]);
    }

    #[test]
    fn bucket_index_is_monotone() {
        let mut last = 0;
        let mut r = 0.5;
        while r < 1e6 {
            let b = bucket_of(r);
            assert!(b >= last);
            last = b;
            r *= 1.1;
        }
        assert_eq!(bucket_of(f64::INFINITY), BUCKETS - 1);
        assert_eq!(bucket_of(0.1), 0);
        assert_eq!(bucket_of(0.8), 0, "good quality: the one queue of its own");
        assert_eq!(bucket_of(0.81), 1);
    }
}
