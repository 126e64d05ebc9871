//! What the thirteen jobs of a design share, kept between jobs in this worker: the
//! design's set-up ([`DesignContext`]: the tuned blade and its modal model) and
//! the study's baseline root loads (the baseline design's trim, Eqs. 6-7), so a
//! perturbation job does not tune the blade again and a trim job does not trim the
//! baseline again.
//!
//! Each entry is keyed by everything it is a function of, as text compared in
//! full (no hash collisions): the analysis build ([`crate::ANALYSIS_ID`]), the
//! study's JSON with the design's study-file parameters applied and, for a set-up,
//! the design's variables (JSON, `f64`s written round-trip exactly). The values
//! are deterministic functions of their keys, so a hit gives the same bits as a
//! fresh build ([`Fresh`]). Both maps are least-recently-used with a few entries:
//! a worker holds the designs whose jobs it is running, a few at a time.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use rotor_api::StudySpec;
use rotor_physics::recipe::{BaselineLoads, DesignContext, Fresh, RecipeError, SharedInputs};

/// Set-ups kept: the designs of a few concurrent jobs (a worker's slots rarely
/// hold more than two or three designs at once).
pub const CONTEXTS: usize = 8;
/// Baseline root loads kept: one per study (with its parameters).
pub const BASELINES: usize = 4;

/// A least-recently-used map of at most `capacity` entries, most recent last.
#[derive(Debug)]
struct Lru<V> {
    capacity: usize,
    entries: Vec<(String, Arc<V>)>,
}

impl<V> Lru<V> {
    fn new(capacity: usize) -> Self {
        Self {
            capacity,
            entries: Vec::new(),
        }
    }

    fn get(&mut self, key: &str) -> Option<Arc<V>> {
        let i = self.entries.iter().position(|(k, _)| k == key)?;
        let e = self.entries.remove(i);
        let v = e.1.clone();
        self.entries.push(e);
        Some(v)
    }

    fn put(&mut self, key: String, value: Arc<V>) {
        self.entries.retain(|(k, _)| *k != key);
        if self.capacity == 0 {
            return;
        }
        if self.entries.len() == self.capacity {
            self.entries.remove(0);
        }
        self.entries.push((key, value));
    }
}

/// Hits and misses so far (the cache's log line and its test).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CacheStats {
    pub context_hits: u64,
    pub context_misses: u64,
    pub baseline_hits: u64,
    pub baseline_misses: u64,
}

#[derive(Debug)]
struct Inner {
    contexts: Lru<DesignContext>,
    baselines: Lru<BaselineLoads>,
    stats: CacheStats,
}

/// The worker's cache of set-ups and baseline loads, shared by its runner
/// threads. A value is built outside the lock: two threads that miss the same key
/// at once both build it (the same bits) and the later insert wins.
#[derive(Debug)]
pub struct StageCache {
    inner: Mutex<Inner>,
}

impl Default for StageCache {
    fn default() -> Self {
        Self::with_capacity(CONTEXTS, BASELINES)
    }
}

impl StageCache {
    /// A cache of at most `contexts` set-ups and `baselines` baseline loads (0:
    /// none kept, every job builds its own, as [`Fresh`]).
    pub fn with_capacity(contexts: usize, baselines: usize) -> Self {
        Self {
            inner: Mutex::new(Inner {
                contexts: Lru::new(contexts),
                baselines: Lru::new(baselines),
                stats: CacheStats::default(),
            }),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Hits and misses so far.
    pub fn stats(&self) -> CacheStats {
        self.lock().stats
    }
}

/// The key of a study (with its parameters applied) in this analysis build.
fn study_key(study: &StudySpec) -> Result<String, RecipeError> {
    let json = serde_json::to_string(study).map_err(|e| RecipeError::Json {
        what: "study (cache key)",
        reason: e.to_string(),
    })?;
    Ok(format!("{}\n{json}", crate::ANALYSIS_ID))
}

impl SharedInputs for StageCache {
    fn context(
        &self,
        study: &StudySpec,
        variables: &BTreeMap<String, f64>,
    ) -> Result<Arc<DesignContext>, RecipeError> {
        let vars = serde_json::to_string(variables).map_err(|e| RecipeError::Json {
            what: "design variables (cache key)",
            reason: e.to_string(),
        })?;
        let key = format!("{}\n{vars}", study_key(study)?);
        {
            let mut inner = self.lock();
            if let Some(c) = inner.contexts.get(&key) {
                inner.stats.context_hits += 1;
                return Ok(c);
            }
        }
        let c = Fresh.context(study, variables)?;
        let mut inner = self.lock();
        inner.stats.context_misses += 1;
        inner.contexts.put(key, c.clone());
        Ok(c)
    }

    fn baseline_loads(&self, study: &StudySpec) -> Result<Arc<BaselineLoads>, RecipeError> {
        let key = study_key(study)?;
        {
            let mut inner = self.lock();
            if let Some(b) = inner.baselines.get(&key) {
                inner.stats.baseline_hits += 1;
                return Ok(b);
            }
        }
        let b = Fresh.baseline_loads(study)?;
        let mut inner = self.lock();
        inner.stats.baseline_misses += 1;
        inner.baselines.put(key, b.clone());
        Ok(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lru_keeps_the_most_recent_entries() {
        let mut l = Lru::new(2);
        l.put("a".into(), Arc::new(1));
        l.put("b".into(), Arc::new(2));
        assert_eq!(l.get("a").as_deref(), Some(&1));
        l.put("c".into(), Arc::new(3));
        assert!(l.get("b").is_none(), "b was the least recently used");
        assert_eq!(l.get("a").as_deref(), Some(&1));
        assert_eq!(l.get("c").as_deref(), Some(&3));
        l.put("c".into(), Arc::new(4));
        assert_eq!(l.get("c").as_deref(), Some(&4));
        assert_eq!(l.entries.len(), 2);
    }
}
