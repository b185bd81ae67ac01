//! Distance fields kept by a key of half-unit cells, each computed for those cells' centres:
//! a pure function of its key, so which thread fills the cache first changes no result.
//! Shared by the measures whose targets move (a block, a food item).

use std::collections::HashMap;
use std::hash::Hash;
use std::sync::{Arc, Mutex};

use crate::Vec2;

use super::grid::DistanceField;

/// Fields kept at most; the cache is emptied when full (its contents never change a result).
const CAPACITY: usize = 512;

#[derive(Clone, Debug)]
pub struct FieldCache<K> {
    fields: Arc<Mutex<HashMap<K, Arc<DistanceField>>>>,
}

impl<K> Default for FieldCache<K> {
    fn default() -> Self {
        Self {
            fields: Arc::new(Mutex::new(HashMap::new())),
        }
    }
}

impl<K: Hash + Eq> FieldCache<K> {
    /// The field of `key`, made by `make` if it is not kept.
    pub fn get(&self, key: K, make: impl FnOnce() -> DistanceField) -> Arc<DistanceField> {
        if let Some(f) = self.fields.lock().expect("the cache lock is never poisoned").get(&key) {
            return f.clone();
        }
        let field = Arc::new(make());
        let mut fields = self.fields.lock().expect("the cache lock is never poisoned");
        if fields.len() >= CAPACITY {
            fields.clear();
        }
        fields.insert(key, field.clone());
        field
    }
}

/// The half-unit cell a point is in, and that cell's centre.
pub fn half_cell(p: Vec2) -> ((i32, i32), Vec2) {
    let (x, y) = ((p.x * 2.0).floor() as i32, (p.y * 2.0).floor() as i32);
    ((x, y), Vec2::new((x as f32 + 0.5) * 0.5, (y as f32 + 0.5) * 0.5))
}
