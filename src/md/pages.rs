//! Where the per-particle arrays live: on the heap ([`Heap`]), or in anonymous memory that the
//! kernel may back with 2 MB pages ([`Huge`]).
//!
//! Every event of the box reaches a few random particles' records, the cells around them and
//! their calendar neighbours. Once the state outgrows the caches, each such access also misses
//! the TLB when the memory is in 4 kB pages, whose TLB covers a few megabytes; in 2 MB pages the
//! same entries cover gigabytes. Linux backs an anonymous mapping with transparent huge pages
//! when the system allows it: always, or (the common setting, `madvise` in
//! /sys/kernel/mm/transparent_hugepage/enabled) for a mapping advised `MADV_HUGEPAGE`, as a
//! [`Pages`] array is. A heap allocation is not advised, so a `Vec` gets 4 kB pages under
//! `madvise`. Where the advice is refused (huge pages off, another system) the pages are the
//! ordinary ones and nothing else changes.
//!
//! A [`Pages`] array is reached through a checked cast of its bytes (no `unsafe` here), a few
//! instructions more at every access than a `Vec`; so the box is generic over the place of its
//! arrays, and only a large one, where the TLB misses cost more, takes [`Huge`].

use std::alloc::{Layout, handle_alloc_error};
use std::fmt;
use std::ops::{Deref, DerefMut};

use bytemuck::Pod;
use memmap2::MmapMut;

/// A place for arrays of plain-old-data records.
pub trait Arrays: Clone + fmt::Debug {
    /// An array of `T` in this place.
    type Of<T: Pod + fmt::Debug>: Deref<Target = [T]> + DerefMut + Clone + fmt::Debug;

    /// Records 0..`len`, record k being `f(k)`.
    fn from_fn<T: Pod + fmt::Debug>(len: usize, f: impl FnMut(usize) -> T) -> Self::Of<T>;

    /// `len` copies of `value`.
    fn filled<T: Pod + fmt::Debug>(value: T, len: usize) -> Self::Of<T> {
        Self::from_fn(len, |_| value)
    }
}

/// Arrays on the heap (`Vec`).
#[derive(Debug, Clone, Copy)]
pub struct Heap;

impl Arrays for Heap {
    type Of<T: Pod + fmt::Debug> = Vec<T>;

    fn from_fn<T: Pod + fmt::Debug>(len: usize, f: impl FnMut(usize) -> T) -> Vec<T> {
        (0..len).map(f).collect()
    }
}

/// Arrays in anonymous mappings advised for huge pages ([`Pages`]).
#[derive(Debug, Clone, Copy)]
pub struct Huge;

impl Arrays for Huge {
    type Of<T: Pod + fmt::Debug> = Pages<T>;

    fn from_fn<T: Pod + fmt::Debug>(len: usize, mut f: impl FnMut(usize) -> T) -> Pages<T> {
        let Ok(layout) = Layout::array::<T>(len) else {
            handle_alloc_error(Layout::new::<T>())
        };
        // A mapping the system refuses ends the process as a failed allocation does.
        let Ok(map) = MmapMut::map_anon(layout.size()) else {
            handle_alloc_error(layout)
        };
        // Refused where huge pages are off: the pages are then the ordinary ones.
        #[cfg(target_os = "linux")]
        let _ = map.advise(memmap2::Advice::HugePage);
        let mut pages = Pages {
            map,
            kind: std::marker::PhantomData,
        };
        for (k, x) in pages.iter_mut().enumerate() {
            *x = f(k);
        }
        pages
    }
}

/// A fixed-length array of records in its own anonymous mapping, advised for huge pages.
pub struct Pages<T> {
    map: MmapMut,
    kind: std::marker::PhantomData<T>,
}

impl<T: Pod> Deref for Pages<T> {
    type Target = [T];

    #[inline(always)]
    fn deref(&self) -> &[T] {
        // A mapping starts on a page, so it is aligned for any record.
        bytemuck::cast_slice(&self.map)
    }
}

impl<T: Pod> DerefMut for Pages<T> {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [T] {
        bytemuck::cast_slice_mut(&mut self.map)
    }
}

impl<T: Pod + fmt::Debug> Clone for Pages<T> {
    fn clone(&self) -> Self {
        Huge::from_fn(self.len(), |k| self[k])
    }
}

impl<T: Pod> fmt::Debug for Pages<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Pages({} × {} bytes)", self.len(), size_of::<T>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_places_hold_what_was_put_in_them() {
        fn check<A: Arrays>() {
            for len in [0, 3, 1_000_000] {
                let mut p = A::from_fn(len, |k| [k as f64, -2.0]);
                assert_eq!(p.len(), len);
                assert!(p.iter().enumerate().all(|(k, &x)| x == [k as f64, -2.0]));
                if len > 0 {
                    p[len - 1] = [3.0, 4.0];
                    let q = p.clone();
                    assert_eq!(q[len - 1], [3.0, 4.0]);
                    assert_eq!(q[..], p[..]);
                }
            }
        }
        check::<Heap>();
        check::<Huge>();
    }
}
