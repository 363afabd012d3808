//! Data derived from the document and the step shown, computed on demand and kept until its
//! key changes: (document version, step) for what depends on the mesh shown, the document
//! version for what depends on the input only. One cache instead of one per datum.

use crate::stats::Stats;
use refinery_engine::lfs::LocalFeatureSize;

/// (document version, step).
pub type Key = (u64, u64);

#[derive(Default)]
pub struct Derived {
    key: Option<Key>,
    stats: Option<Stats>,
    vertex_count: Option<usize>,
    lfs: Option<(u64, LocalFeatureSize)>,
}

impl Derived {
    /// Forgets what belongs to another (version, step).
    fn at(&mut self, key: Key) {
        if self.key != Some(key) {
            self.key = Some(key);
            self.stats = None;
            self.vertex_count = None;
        }
    }

    /// The statistics of the mesh at `key`.
    pub fn stats(&mut self, key: Key, compute: impl FnOnce() -> Stats) -> &Stats {
        self.at(key);
        self.stats.get_or_insert_with(compute)
    }

    /// The number of live vertices of the mesh at `key`.
    pub fn vertex_count(&mut self, key: Key, compute: impl FnOnce() -> usize) -> usize {
        self.at(key);
        *self.vertex_count.get_or_insert_with(compute)
    }

    /// The local feature size of the input of document `version`.
    pub fn lfs(
        &mut self,
        version: u64,
        compute: impl FnOnce() -> LocalFeatureSize,
    ) -> &LocalFeatureSize {
        if self.lfs.as_ref().is_none_or(|l| l.0 != version) {
            self.lfs = Some((version, compute()));
        }
        &self.lfs.as_ref().expect("just set").1
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn recomputes_only_when_the_key_changes() {
        let mut d = Derived::default();
        let mut calls = 0;
        for key in [(1, 0), (1, 0), (1, 5), (1, 5), (2, 5)] {
            d.vertex_count(key, || {
                calls += 1;
                key.1 as usize
            });
        }
        assert_eq!(calls, 3);
        assert_eq!(d.vertex_count((2, 5), || 99), 5);
    }
}
