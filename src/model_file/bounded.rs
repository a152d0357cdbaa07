//! Array fields read with a hard length cap, so that a hostile or broken file cannot
//! make the loader allocate more than the cap allows, whatever the file claims.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{Deserialize, Deserializer, Error, SeqAccess, Visitor};

use super::{MAX_INPUT_FILES, MAX_NEURONS};

/// A per-neuron array (centres, weights): at most [`MAX_NEURONS`] entries.
pub(super) fn neuron_vec<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    d.deserialize_seq(BoundedVec::<T>::new(MAX_NEURONS))
}

/// The provenance's input file list: at most [`MAX_INPUT_FILES`] entries.
pub(super) fn file_vec<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    d.deserialize_seq(BoundedVec::<T>::new(MAX_INPUT_FILES))
}

/// Visits a sequence into a `Vec`, failing at entry `max + 1`.
struct BoundedVec<T> {
    max: usize,
    item: PhantomData<T>,
}

impl<T> BoundedVec<T> {
    fn new(max: usize) -> Self {
        Self {
            max,
            item: PhantomData,
        }
    }
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for BoundedVec<T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of at most {} entries", self.max)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        // The size hint comes from the file: trust it only up to a small capacity.
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1024));
        while let Some(item) = seq.next_element()? {
            if out.len() == self.max {
                return Err(A::Error::custom(format_args!(
                    "more than {} entries; expected at most {}",
                    self.max, self.max
                )));
            }
            out.push(item);
        }
        Ok(out)
    }
}
