//! Small least-recently-used cache of fixed-width blocks of `f64`, allocated once.
//!
//! Shared by the lazily tabulated roads and the wheel envelope. Lookup of the block used last is
//! one integer compare; other hits scan `SLOTS` keys; a miss evicts the least recently used slot
//! and the caller fills it. Never allocates after construction.

/// Number of nodes per block (a power of two).
pub(crate) const BLOCK: usize = 1024;
/// `log2(BLOCK)`.
pub(crate) const BLOCK_BITS: u32 = 10;
/// Number of cached blocks.
const SLOTS: usize = 4;
/// Key of an empty slot (never a real block key, which stay within +-2^21).
const EMPTY: i64 = i64::MIN;

/// LRU cache of `SLOTS` blocks of `width` values each.
#[derive(Clone, Debug)]
pub(crate) struct BlockCache {
    width: usize,
    keys: [i64; SLOTS],
    stamps: [u64; SLOTS],
    tick: u64,
    last_key: i64,
    last_base: usize,
    /// Storage of all slots, slot `s` at `s*width .. (s+1)*width`.
    pub(crate) data: Vec<f64>,
}

impl BlockCache {
    /// Empty cache of blocks of `width` values.
    pub(crate) fn new(width: usize) -> Self {
        BlockCache {
            width,
            keys: [EMPTY; SLOTS],
            stamps: [0; SLOTS],
            tick: 0,
            last_key: EMPTY,
            last_base: 0,
            data: vec![0.0; width * SLOTS],
        }
    }

    /// Offset in `data` of block `key` if it is the block used last (the hot path).
    #[inline(always)]
    pub(crate) fn hot(&self, key: i64) -> Option<usize> {
        (key == self.last_key).then_some(self.last_base)
    }

    /// Offset in `data` of block `key` and whether the caller must fill it (a miss).
    pub(crate) fn find_or_claim(&mut self, key: i64) -> (usize, bool) {
        self.tick += 1;
        let (slot, miss) = match self.keys.iter().position(|&k| k == key) {
            Some(s) => (s, false),
            None => {
                let mut victim = 0;
                for s in 1..SLOTS {
                    if self.stamps[s] < self.stamps[victim] {
                        victim = s;
                    }
                }
                self.keys[victim] = key;
                (victim, true)
            }
        };
        self.stamps[slot] = self.tick;
        self.last_key = key;
        self.last_base = slot * self.width;
        (self.last_base, miss)
    }

    /// Forget every block (the next lookups refill).
    pub(crate) fn clear(&mut self) {
        self.keys = [EMPTY; SLOTS];
        self.last_key = EMPTY;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lru_eviction() {
        let mut c = BlockCache::new(3);
        for k in 0..SLOTS as i64 {
            assert!(c.find_or_claim(k).1);
        }
        assert!(!c.find_or_claim(0).1); // hit, 0 becomes most recent
        assert_eq!(c.hot(0), Some(c.find_or_claim(0).0));
        assert!(c.find_or_claim(100).1); // evicts 1, the least recent
        assert!(!c.find_or_claim(0).1);
        assert!(c.find_or_claim(1).1);
        assert_eq!(c.hot(5), None);
        c.clear();
        assert!(c.find_or_claim(0).1);
        assert_eq!(c.data.len(), 3 * SLOTS);
    }
}
