//! The checks at the C boundary: pointer arguments (NULL, alignment) read
//! or written only once checked, and the guard that turns a panic into
//! `QS_INTERNAL_ERROR` on the host and writes the optional error report.

use core::ffi::CStr;

use crate::error::{qs_error, Failure};
use crate::status::qs_status;

/// Reads the value `p` points to, or the failure of the argument named
/// `argument` when `p` is NULL or misaligned.
///
/// # Safety
/// A non-NULL, aligned `p` must point to a readable, initialised `T`
/// (every type read here is plain numbers, for which any bits are a
/// value).
pub unsafe fn read<T: Copy>(p: *const T, argument: &'static CStr) -> Result<T, Failure> {
    check(p, argument)?;
    // SAFETY: checked non-NULL and aligned; readable by the contract.
    Ok(unsafe { p.read() })
}

/// `p` as a checked out-pointer, or the failure of the argument.
pub fn out<T>(p: *mut T, argument: &'static CStr) -> Result<Out<T>, Failure> {
    check(p.cast_const(), argument)?;
    Ok(Out(p))
}

/// NULL and alignment checks of a pointer argument.
pub fn check<T>(p: *const T, argument: &'static CStr) -> Result<(), Failure> {
    if p.is_null() {
        Err(Failure::null(argument))
    } else if !p.is_aligned() {
        Err(Failure::misaligned(argument))
    } else {
        Ok(())
    }
}

/// Non-zero when `p` is NULL or misaligned: OR the faults of several
/// pointers and test once (the steps' fast path; [`check`] names the
/// failure).
#[inline(always)]
pub fn fault<T>(p: *const T) -> usize {
    (p.addr() & (core::mem::align_of::<T>() - 1)) | usize::from(p.is_null())
}

/// An out-pointer that was checked not NULL and aligned.
#[derive(Debug)]
pub struct Out<T>(*mut T);

impl<T> Out<T> {
    /// Writes `value` (without reading or dropping what was there).
    ///
    /// # Safety
    /// The pointer must point to memory writable as a `T`.
    pub unsafe fn write(self, value: T) {
        // SAFETY: checked non-NULL and aligned; writable by the contract.
        unsafe { self.0.write(value) }
    }
}

/// Runs one entry point: `body` under the panic guard, its failure written
/// to `*error` when `error` is not NULL. A misaligned `error` is refused
/// before anything runs.
///
/// # Safety
/// A non-NULL, aligned `error` must point to memory writable as a
/// [`qs_error`].
pub unsafe fn run(error: *mut qs_error, body: impl FnOnce() -> Result<(), Failure>) -> qs_status {
    if !error.is_null() && !error.is_aligned() {
        return qs_status::QS_MISALIGNED;
    }
    match guarded(body).unwrap_or_else(|| Err(internal())) {
        Ok(()) => qs_status::QS_OK,
        // SAFETY: forwarded contract; `error` is NULL or aligned.
        Err(failure) => unsafe { report(error, failure) },
    }
}

/// Writes `failure`'s details to `*error` unless `error` is NULL, and
/// returns its status.
///
/// # Safety
/// `error` NULL, or aligned and writable as a [`qs_error`].
pub unsafe fn report(error: *mut qs_error, failure: Failure) -> qs_status {
    if !error.is_null() {
        // SAFETY: non-NULL, aligned and writable by the contract.
        unsafe { error.write(failure.detail) };
    }
    failure.status
}

/// The failure of a panic caught at the boundary.
pub fn internal() -> Failure {
    Failure::argument(
        qs_status::QS_INTERNAL_ERROR,
        c"",
        c"a panic was caught at the C boundary",
    )
}

/// `body`'s result, or `None` when it panicked (caught).
#[cfg(not(target_os = "none"))]
#[inline(always)]
pub fn guarded<R>(body: impl FnOnce() -> R) -> Option<R> {
    // The body's captures are the call's own arguments and locals; after a
    // panic nothing of them is used again, and the storage a step was
    // changing is cleared by the step.
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)).ok()
}

/// `body`'s result: on a bare-metal target a panic goes to the panic
/// handler.
#[cfg(target_os = "none")]
#[inline(always)]
pub fn guarded<R>(body: impl FnOnce() -> R) -> Option<R> {
    Some(body())
}

#[cfg(test)]
#[allow(clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_an_internal_error_with_its_report() {
        let mut report = Failure::null(c"x").detail;
        // SAFETY: `report` is a live qs_error.
        let status = unsafe { run(&mut report, || panic!("a test panic")) };
        assert_eq!(status, qs_status::QS_INTERNAL_ERROR);
        // SAFETY: the message is a static C string.
        let message = unsafe { CStr::from_ptr(report.message) };
        assert_eq!(message, c"a panic was caught at the C boundary");
    }

    #[test]
    fn null_and_misaligned_pointers_are_refused() {
        let words = [0u32; 2];
        let base = words.as_ptr();
        assert_eq!(
            check(core::ptr::null::<u32>(), c"p").map_err(|f| f.status),
            Err(qs_status::QS_NULL_POINTER)
        );
        let odd = base.cast::<u8>().wrapping_add(1).cast::<u32>();
        assert_eq!(
            check(odd, c"p").map_err(|f| f.status),
            Err(qs_status::QS_MISALIGNED)
        );
        assert_eq!(check(base, c"p"), Ok(()));
        assert_eq!(fault(base), 0);
        assert_ne!(fault(odd), 0);
        assert_ne!(fault(core::ptr::null::<u32>()), 0);
        // A misaligned report is refused before the body runs.
        let mut ran = false;
        let bad_report = base
            .cast::<u8>()
            .wrapping_add(1)
            .cast::<qs_error>()
            .cast_mut();
        // SAFETY: a misaligned `error` is refused before any access.
        let status = unsafe {
            run(bad_report, || {
                ran = true;
                Ok(())
            })
        };
        assert_eq!((status, ran), (qs_status::QS_MISALIGNED, false));
    }
}
