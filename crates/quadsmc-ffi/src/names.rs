//! Static C strings for names the core keeps as Rust strings (estimate
//! names, configuration field names): NUL-terminated copies packed into
//! one array at compile time, so no name is allocated or formatted.

use core::ffi::CStr;

/// The bytes that [`CNames::new`] needs for `names`: each name and its NUL.
pub const fn packed_len(names: &[&str]) -> usize {
    let mut total = 0;
    let mut i = 0;
    while i < names.len() {
        total += names[i].len() + 1;
        i += 1;
    }
    total
}

/// `N` names as NUL-terminated strings packed into `BYTES` bytes
/// ([`packed_len`] of the names).
#[derive(Debug)]
pub struct CNames<const N: usize, const BYTES: usize> {
    bytes: [u8; BYTES],
    starts: [usize; N],
}

impl<const N: usize, const BYTES: usize> CNames<N, BYTES> {
    /// Packs `names`; a name holding a NUL, or a `BYTES` other than their
    /// [`packed_len`], fails the build (this is evaluated at compile time
    /// for every static that uses it).
    pub const fn new(names: [&str; N]) -> Self {
        let mut bytes = [0u8; BYTES];
        let mut starts = [0usize; N];
        let mut at = 0;
        let mut i = 0;
        while i < N {
            let name = names[i].as_bytes();
            starts[i] = at;
            let mut j = 0;
            while j < name.len() {
                assert!(name[j] != 0, "a name holds a NUL");
                bytes[at] = name[j];
                at += 1;
                j += 1;
            }
            bytes[at] = 0;
            at += 1;
            i += 1;
        }
        assert!(at == BYTES, "BYTES is not packed_len(names)");
        Self { bytes, starts }
    }

    /// The `i`-th name.
    pub fn get(&'static self, i: usize) -> Option<&'static CStr> {
        let start = *self.starts.get(i)?;
        CStr::from_bytes_until_nul(self.bytes.get(start..)?).ok()
    }

    /// The name equal to `name`.
    pub fn find(&'static self, name: &str) -> Option<&'static CStr> {
        (0..N)
            .filter_map(|i| self.get(i))
            .find(|c| c.to_bytes() == name.as_bytes())
    }
}

/// A [`CNames`] static for a constant array of names.
macro_rules! c_names {
    ($(#[$doc:meta])* $name:ident = $names:expr) => {
        $(#[$doc])*
        pub static $name: $crate::names::CNames<
            { $names.len() },
            { $crate::names::packed_len(&$names) },
        > = $crate::names::CNames::new($names);
    };
}
pub(crate) use c_names;

#[cfg(test)]
mod tests {
    c_names!(
        /// Three names, one empty.
        THREE = ["alpha", "", "gamma"]
    );

    #[test]
    fn names_come_back_nul_terminated_in_order() {
        assert_eq!(THREE.get(0), Some(c"alpha"));
        assert_eq!(THREE.get(1), Some(c""));
        assert_eq!(THREE.get(2), Some(c"gamma"));
        assert_eq!(THREE.get(3), None);
        assert_eq!(THREE.find("gamma"), Some(c"gamma"));
        assert_eq!(THREE.find("delta"), None);
    }
}
