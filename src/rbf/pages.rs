//! The trainer's large arrays, in memory the operating system is asked to back with
//! huge pages.
//!
//! A step of a 3,000-point fit streams about 35 MB: the packed kernel triangle and
//! the basis vectors. In 4 KiB pages that is some 9,000 pages a step, more than a
//! core's TLB maps, so nearly every page read starts with a page-table walk. In
//! 2 MiB pages it is under twenty. On Linux, arrays of at least [`MAP_FROM_BYTES`] are
//! anonymous memory maps advised `MADV_HUGEPAGE` (transparent huge pages, which the
//! kernel honours unless its `transparent_hugepage` setting is `never`). Elsewhere,
//! for smaller arrays, or when a map cannot be made, they are ordinary vectors.
//!
//! What is stored, and the arithmetic on it, is the same either way; only the speed
//! differs. The maps pay: with none (every array an ordinary vector), the benchmark
//! fits took 1.97–2.06 s instead of 1.86–1.88 s at 3,000 points and 80–82 ms instead
//! of 67–74 ms at 1,000 (criterion, two rounds in alternation, 2026-12-17, with
//! `transparent_hugepage` set to `madvise`).

use std::ops::{Deref, DerefMut};

use bytemuck::Pod;
use memmap2::{MmapMut, MmapOptions};

/// Arrays from this size on (one huge page) are mapped.
pub const MAP_FROM_BYTES: usize = 2 << 20;

/// A growable array with a capacity fixed up front, mapped for huge pages when it is
/// large (see the module docs). It dereferences to the slice of its elements.
pub struct PagedVec<T: Pod> {
    storage: Storage<T>,
}

enum Storage<T> {
    Heap(Vec<T>),
    /// `len` elements of the map are in use.
    Map {
        map: MmapMut,
        len: usize,
    },
}

impl<T: Pod> PagedVec<T> {
    /// An empty array with room for `capacity` elements. Growing past that is allowed
    /// (the elements then move to an ordinary vector), but the capacity should be
    /// an upper bound.
    ///
    /// A map only reserves address space; its pages are committed as they are
    /// written. If a large map cannot be made, the ordinary vector that takes its
    /// place grows as needed rather than reserving the whole capacity.
    pub fn with_capacity(capacity: usize) -> Self {
        let storage = if is_large::<T>(capacity) {
            match map::<T>(capacity) {
                Some(map) => Storage::Map { map, len: 0 },
                None => Storage::Heap(Vec::new()),
            }
        } else {
            Storage::Heap(Vec::with_capacity(capacity))
        };
        Self { storage }
    }

    /// `len` zeroed elements (an anonymous map is zero-filled).
    pub fn zeroed(len: usize) -> Self {
        match map::<T>(len) {
            Some(map) => Self {
                storage: Storage::Map { map, len },
            },
            None => Self {
                storage: Storage::Heap(vec![T::zeroed(); len]),
            },
        }
    }

    /// Whether the elements are in a huge-page map.
    pub fn is_mapped(&self) -> bool {
        matches!(self.storage, Storage::Map { .. })
    }

    /// Append the elements of `items`.
    pub fn extend<I: IntoIterator<Item = T>>(&mut self, items: I) {
        let mut items = items.into_iter();
        if let Storage::Map { map, len } = &mut self.storage {
            let all: &mut [T] = bytemuck::cast_slice_mut(&mut map[..]);
            for slot in &mut all[*len..] {
                match items.next() {
                    Some(item) => {
                        *slot = item;
                        *len += 1;
                    }
                    None => return,
                }
            }
            // Full: the rest, if any, goes to the heap with what is here.
            let mut rest = items.peekable();
            if rest.peek().is_none() {
                return;
            }
            let mut vec = Vec::with_capacity(2 * *len);
            vec.extend_from_slice(&all[..*len]);
            vec.extend(rest);
            self.storage = Storage::Heap(vec);
            return;
        }
        if let Storage::Heap(vec) = &mut self.storage {
            vec.extend(items);
        }
    }

    /// Append a copy of `items` (one block copy while the map has room).
    pub fn extend_from_slice(&mut self, items: &[T]) {
        if let Storage::Map { map, len } = &mut self.storage {
            let all: &mut [T] = bytemuck::cast_slice_mut(&mut map[..]);
            if let Some(free) = all.get_mut(*len..*len + items.len()) {
                free.copy_from_slice(items);
                *len += items.len();
                return;
            }
        }
        self.extend(items.iter().copied());
    }
}

/// Whether `len` elements of `T` are worth a map ([`MAP_FROM_BYTES`]).
fn is_large<T>(len: usize) -> bool {
    len.checked_mul(std::mem::size_of::<T>())
        .is_none_or(|bytes| bytes >= MAP_FROM_BYTES)
}

/// A zero-filled map for `len` elements of `T`, advised for huge pages; `None` when it
/// is too small to be worth one, or cannot be made.
fn map<T: Pod>(len: usize) -> Option<MmapMut> {
    if !is_large::<T>(len) {
        return None;
    }
    let bytes = len.checked_mul(std::mem::size_of::<T>())?;
    let map = MmapOptions::new().len(bytes).map_anon().ok()?;
    // The elements are read as `T`: the map must be aligned for them (it is page
    // aligned) and hold a whole number of them.
    bytemuck::try_cast_slice::<u8, T>(&map[..]).ok()?;
    #[cfg(target_os = "linux")]
    {
        // Only advice: if the kernel declines, the map works with small pages.
        let _ = map.advise(memmap2::Advice::HugePage);
    }
    Some(map)
}

impl<T: Pod> Deref for PagedVec<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        match &self.storage {
            Storage::Heap(vec) => vec,
            Storage::Map { map, len } => &bytemuck::cast_slice(&map[..])[..*len],
        }
    }
}

impl<T: Pod> DerefMut for PagedVec<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        match &mut self.storage {
            Storage::Heap(vec) => vec,
            Storage::Map { map, len } => &mut bytemuck::cast_slice_mut(&mut map[..])[..*len],
        }
    }
}

impl<T: Pod + std::fmt::Debug> std::fmt::Debug for PagedVec<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Elements of a map's worth of `f64`.
    const BIG: usize = MAP_FROM_BYTES / 8;

    #[test]
    fn large_arrays_are_mapped_and_small_ones_are_not() {
        assert!(PagedVec::<f64>::with_capacity(BIG).is_mapped());
        assert!(PagedVec::<f32>::zeroed(2 * BIG).is_mapped());
        assert!(!PagedVec::<f64>::with_capacity(BIG - 1).is_mapped());
        assert!(!PagedVec::<f64>::zeroed(10).is_mapped());
    }

    #[test]
    fn a_mapped_array_holds_what_a_vector_would() {
        for capacity in [10, BIG] {
            let mut v = PagedVec::<f64>::with_capacity(capacity);
            let mut reference = Vec::new();
            for step in 0..4 {
                let items: Vec<f64> = (0..capacity / 4).map(|i| (i * step) as f64 + 0.5).collect();
                v.extend_from_slice(&items);
                reference.extend_from_slice(&items);
            }
            v.extend([1.0, 2.0]);
            reference.extend([1.0, 2.0]);
            assert_eq!(&v[..], &reference[..], "capacity {capacity}");
            v[3] = -7.0;
            assert_eq!(v[3], -7.0);
        }
    }

    #[test]
    fn growing_past_the_capacity_moves_to_the_heap_and_keeps_everything() {
        let mut v = PagedVec::<f64>::with_capacity(BIG);
        assert!(v.is_mapped());
        v.extend((0..BIG).map(|i| i as f64));
        assert!(v.is_mapped(), "exactly full stays mapped");
        v.extend((0..5).map(|i| -(i as f64)));
        assert!(!v.is_mapped());
        assert_eq!(v.len(), BIG + 5);
        assert!(v[..BIG].iter().enumerate().all(|(i, &x)| x == i as f64));
        assert_eq!(&v[BIG..], &[0.0, -1.0, -2.0, -3.0, -4.0]);
        // A slice that does not fit is appended whole, on the heap.
        let mut w = PagedVec::<f64>::with_capacity(BIG);
        w.extend_from_slice(&vec![2.5; BIG - 1]);
        assert!(w.is_mapped());
        w.extend_from_slice(&[1.0, 2.0, 3.0]);
        assert!(!w.is_mapped());
        assert_eq!(w.len(), BIG + 2);
        assert!(w[..BIG - 1].iter().all(|&x| x == 2.5));
        assert_eq!(&w[BIG - 1..], &[1.0, 2.0, 3.0]);
    }

    #[test]
    fn a_capacity_that_cannot_be_mapped_gives_a_vector_that_grows() {
        // Far more address space than any machine has: the map fails, and nothing
        // of that size is reserved instead.
        let mut v = PagedVec::<f64>::with_capacity(usize::MAX / 16);
        assert!(!v.is_mapped());
        v.extend_from_slice(&[1.0, 2.0, 3.0]);
        assert_eq!(&v[..], &[1.0, 2.0, 3.0]);
    }

    #[test]
    fn zeroed_arrays_are_zero() {
        for len in [0, 3, BIG + 1] {
            let v = PagedVec::<f64>::zeroed(len);
            assert_eq!(v.len(), len);
            assert!(v.iter().all(|&x| x == 0.0));
        }
    }
}
