//! A ring buffer of fixed capacity, allocated once (the latency buffers of (S44), (S46) and
//! (S47)): pushing onto a full ring drops its oldest entry; nothing is allocated after `new`.

use crate::error::{ParamError, Rule};

/// A first-in first-out buffer of at most `capacity` entries.
#[derive(Debug, Clone)]
pub struct Ring<T: Copy> {
    slots: Vec<T>,
    capacity: usize,
    head: usize,
    len: usize,
}

/// The largest ring a scenario may ask for (a latency of 10⁶ plant steps).
pub const MAX_RING: usize = 1_000_001;

impl<T: Copy> Ring<T> {
    /// An empty ring of `capacity` ≥ 1 entries (`name` is the parameter the capacity comes
    /// from, for the error).
    ///
    /// # Errors
    /// A [`ParamError`] at `name` when `capacity` exceeds [`MAX_RING`] or cannot be allocated.
    pub fn new(name: &str, capacity: usize) -> Result<Self, ParamError> {
        let capacity = capacity.max(1);
        let too_long = || {
            ParamError::new(
                name,
                Rule::Other(format!(
                    "needs a buffer of {capacity} entries, more than the {MAX_RING} allowed"
                )),
            )
        };
        if capacity > MAX_RING {
            return Err(too_long());
        }
        let mut slots = Vec::new();
        slots.try_reserve_exact(capacity).map_err(|_| too_long())?;
        Ok(Self {
            slots,
            capacity,
            head: 0,
            len: 0,
        })
    }

    /// Its capacity.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Entries held.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Nothing held.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Forgets every entry.
    pub fn clear(&mut self) {
        self.head = 0;
        self.len = 0;
    }

    #[inline]
    fn slot(&self, i: usize) -> usize {
        let s = self.head + i;
        if s >= self.capacity {
            s - self.capacity
        } else {
            s
        }
    }

    /// Appends `value`, dropping the oldest entry when full.
    #[inline]
    pub fn push(&mut self, value: T) {
        if self.len == self.capacity {
            self.head = self.slot(1);
            self.len -= 1;
        }
        let s = self.slot(self.len);
        if s < self.slots.len() {
            self.slots[s] = value;
        } else {
            // Filling the reserved storage for the first time (never beyond `capacity`).
            self.slots.push(value);
        }
        self.len += 1;
    }

    /// The oldest entry.
    #[inline]
    pub fn front(&self) -> Option<&T> {
        (self.len > 0).then(|| &self.slots[self.head])
    }

    /// The newest entry.
    #[inline]
    pub fn back(&self) -> Option<&T> {
        (self.len > 0).then(|| &self.slots[self.slot(self.len - 1)])
    }

    /// Removes and returns the oldest entry.
    #[inline]
    pub fn pop(&mut self) -> Option<T> {
        let v = *self.front()?;
        self.head = self.slot(1);
        self.len -= 1;
        Some(v)
    }

    /// Entry `i`, 0 the oldest.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&T> {
        (i < self.len).then(|| &self.slots[self.slot(i)])
    }

    /// Entry `i`, 0 the oldest, to change in place.
    #[inline]
    pub fn get_mut(&mut self, i: usize) -> Option<&mut T> {
        if i < self.len {
            let s = self.slot(i);
            Some(&mut self.slots[s])
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_ring_drops_its_oldest_entry_without_growing() {
        let mut r = Ring::new("n", 3).unwrap();
        assert!(r.is_empty() && r.front().is_none() && r.pop().is_none());
        for v in 0..5 {
            r.push(v);
        }
        assert_eq!((r.len(), r.capacity()), (3, 3));
        assert_eq!((r.front(), r.back()), (Some(&2), Some(&4)));
        assert_eq!(
            [r.get(0), r.get(1), r.get(2), r.get(3)],
            [Some(&2), Some(&3), Some(&4), None]
        );
        *r.get_mut(1).unwrap() = 30;
        assert_eq!(r.pop(), Some(2));
        assert_eq!(r.pop(), Some(30));
        r.push(5);
        assert_eq!((r.pop(), r.pop(), r.pop()), (Some(4), Some(5), None));
        r.clear();
        assert!(r.is_empty());
        assert!(Ring::<f64>::new("latency", MAX_RING + 1).is_err());
    }
}
