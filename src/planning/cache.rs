//! Keeping a planner's tables between plans of one library: what the viewer does between refits.
//!
//! Before a beam planner searches it works out per-step features, pools and trees over the library
//! ([`BeamTables`]): under a millisecond for the bundled library, but 35–40 ms for a capture database of 3,000 steps,
//! as long as replanning the end of a 60 s path after a drag. A refit of the same library and method takes the
//! tables the last one made.

use std::sync::{Arc, Mutex, PoisonError};

use super::beam::{BeamFit, BeamTables};
use super::planner::{Method, Planner};
use crate::motion::library::Library;

/// The tables of the last library and method planned through it. Cheap to share between threads.
#[derive(Default)]
pub struct PlannerCache {
    kept: Mutex<Option<Kept>>,
}

struct Kept {
    /// Held so that the tables are only taken for this very library (a new one never shares its address).
    library: Arc<Library>,
    method: Method,
    tables: Arc<BeamTables>,
}

impl PlannerCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// A planner of `method` over `library`, with the tables kept from the last plan of the same library and method
    /// where there was one; the tables it makes are kept for the next.
    pub fn planner<'a>(&self, library: &'a Arc<Library>, method: Method) -> Box<dyn Planner + 'a> {
        let Some(options) = method.spec().beam_options else { return (method.spec().build)(library) };
        let options = options();
        // The lock is held only to look and to store: tables are made outside it (on every core, which a caller on
        // a rayon thread could otherwise wait on while holding it), and tables of another library are let go first
        // rather than kept beside the new ones. A thread that panicked holding it left at worst tables of another
        // library, which are not taken: the cache is only ever a shortcut.
        let lock = || self.kept.lock().unwrap_or_else(PoisonError::into_inner);
        let found = {
            let mut kept = lock();
            match kept.as_ref() {
                Some(k) if Arc::ptr_eq(&k.library, library) && k.method == method => Some(Arc::clone(&k.tables)),
                _ => {
                    *kept = None;
                    None
                }
            }
        };
        let fit = match found {
            Some(tables) => BeamFit::with_tables(library, options, tables),
            None => BeamFit::new(library, options),
        };
        *lock() = Some(Kept { library: Arc::clone(library), method, tables: fit.tables() });
        Box::new(fit.named(method.name()))
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::motion::library::BuildOptions;
    use crate::planning::path::PathFile;
    use crate::planning::{fit, prepare_library};

    #[test]
    fn a_kept_planner_plans_as_a_new_one_and_only_for_its_own_library() -> Result<(), Box<dyn std::error::Error>> {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/mocap/bandai");
        let library =
            Arc::new(prepare_library(Library::build(&[dir], &BuildOptions::default(), &|_| {})?.0, Method::BEST).0);
        let path = PathFile::builtin("spiral").ok_or("no spiral")?;
        let cache = PlannerCache::new();
        let first = cache.planner(&library, Method::BEST).plan(&path)?;
        let kept =
            cache.kept.lock().map_err(|_| "poisoned")?.as_ref().map(|k| Arc::clone(&k.tables)).ok_or("none kept")?;
        let again = cache.planner(&library, Method::BEST).plan(&path)?;
        let same = cache.kept.lock().map_err(|_| "poisoned")?.as_ref().is_some_and(|k| Arc::ptr_eq(&k.tables, &kept));
        assert!(same, "the second plan made its tables anew");
        let fresh = fit(&library, &path, Method::BEST)?;
        assert_eq!(first.steps, fresh.steps);
        assert_eq!(again.steps, fresh.steps);
        assert_eq!(again.method, "best");
        // Another library with the same steps is another library: its tables are its own.
        let copy = Arc::new(Library::clone(&library));
        cache.planner(&copy, Method::BEST).plan(&path)?;
        let replaced =
            cache.kept.lock().map_err(|_| "poisoned")?.as_ref().is_some_and(|k| !Arc::ptr_eq(&k.tables, &kept));
        assert!(replaced, "a copy of the library took the first one's tables");
        // The greedy planner has none to keep.
        assert_eq!(cache.planner(&library, Method::GREEDY).name(), "greedy");
        Ok(())
    }
}
