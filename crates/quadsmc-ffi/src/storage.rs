//! The caller's memory for one controller: [`qs_controller`], a block of
//! fixed size and alignment, and what [`qs_controller_init`] writes into
//! it: a [`Slot`] that starts with an init marker, then the core's
//! [`AnyController`], whose tag is the kind (`#[repr(C, u32)]`).
//!
//! [`qs_controller_init`]: crate::init::qs_controller_init

use core::mem::{align_of, size_of};

use core::mem::offset_of;

use quadsmc_core::{AnyController, Controller, ControllerKind};

use crate::boundary::{self, check, Out};
use crate::error::Failure;
use crate::status::qs_status;

/// Bytes of a `qs_controller`. What it holds takes 940 with PC, the
/// largest controller (PC 924, SBC 472, BSMC 496, ASMC 568, and a 16-byte
/// header: the marker, l, m·g and the kind's tag), on x86-64 and on a
/// Cortex-M4F alike; the rest is room for the core to grow without a
/// change of this ABI.
pub const QS_CONTROLLER_SIZE: usize = 1024;

/// Alignment of a `qs_controller` (bytes).
pub const QS_CONTROLLER_ALIGN: usize = 8;

/// The storage of one controller, owned by the caller: declare it
/// (static, on the stack or in a struct; it needs no heap) and pass it to
/// `qs_controller_init`, which writes the controller into it. Its bytes
/// are private. It holds plain numbers: a copy (memcpy, assignment) of an
/// initialised one is an independent controller with the same state.
///
/// Storage that `qs_controller_init` never succeeded on reads as
/// uninitialised (`QS_NOT_INITIALISED`) by an init marker; zeroed storage
/// (static storage is) is always recognised as such. A pointer to it must
/// be aligned to `QS_CONTROLLER_ALIGN` (`QS_MISALIGNED` otherwise), which
/// the type's own alignment gives.
#[allow(non_camel_case_types)]
#[repr(C, align(8))]
#[derive(Clone, Copy, Debug)]
pub struct qs_controller {
    /// Private.
    pub opaque: [u8; QS_CONTROLLER_SIZE],
}

/// The init marker, "QSC1" in ASCII, at the start of an initialised
/// storage.
const MARKER: u32 = u32::from_be_bytes(*b"QSC1");

/// What an initialised `qs_controller` holds.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Slot {
    /// [`MARKER`] once initialised.
    marker: u32,
    /// The arm length l (m), to turn the core's u2, u3 into torques.
    pub arm_length: f32,
    /// m·g (N), the thrust of the safe outputs the boundary writes itself.
    pub weight: f32,
    /// The controller; its tag (the first u32) is its kind's code.
    controller: AnyController<f32>,
}

const _: () = assert!(size_of::<Slot>() <= QS_CONTROLLER_SIZE);
const _: () = assert!(align_of::<Slot>() <= QS_CONTROLLER_ALIGN);
const _: () = assert!(size_of::<qs_controller>() == QS_CONTROLLER_SIZE);
const _: () = assert!(align_of::<qs_controller>() == QS_CONTROLLER_ALIGN);

impl Slot {
    /// The slot of a built controller.
    pub fn new(arm_length: f32, weight: f32, controller: AnyController<f32>) -> Self {
        Self {
            marker: MARKER,
            arm_length,
            weight,
            controller,
        }
    }

    /// The live controller behind the contract every kind keeps.
    pub fn controller(&mut self) -> &mut dyn Controller<f32> {
        self.controller.as_controller()
    }

    /// The live controller, read only.
    pub fn view(&self) -> &dyn Controller<f32> {
        self.controller.as_view()
    }

    /// The kind.
    pub fn kind(&self) -> ControllerKind {
        self.controller.kind()
    }

    /// The controller as the registry holds it.
    pub fn any(&self) -> &AnyController<f32> {
        &self.controller
    }

    /// Puts `controller` in place of the slot's, which must be of the same
    /// vehicle (its arm length and weight are kept).
    pub fn replace(&mut self, controller: AnyController<f32>) {
        self.controller = controller;
    }
}

/// The slot of an initialised storage, after the pointer checks and the
/// marker and kind checks.
///
/// # Safety
/// A non-NULL, aligned `p` must point to a `qs_controller` that is valid
/// for reads and writes for the returned lifetime and is not otherwise
/// accessed meanwhile (zeroed or written by `qs_controller_init`; bytes
/// never written at all are indeterminate, in Rust as in C).
pub unsafe fn slot<'a>(p: *mut qs_controller) -> Result<&'a mut Slot, Failure> {
    // SAFETY: forwarded contract.
    unsafe { marked(p.cast_const())? };
    // SAFETY: marked: a whole `Slot` was written there, its tag a kind's.
    Ok(unsafe { &mut *p.cast::<Slot>() })
}

/// The storage `p` as the out-pointer an init writes its slot through,
/// after the pointer checks against the storage's own alignment (8), not
/// the slot's (4).
pub fn slot_out(p: *mut qs_controller) -> Result<Out<Slot>, Failure> {
    check(p.cast_const(), c"controller")?;
    boundary::out(p.cast::<Slot>(), c"controller")
}

/// The slot of an initialised storage, read only, after the same checks
/// as [`slot`].
///
/// # Safety
/// A non-NULL, aligned `p` must point to a `qs_controller` that is valid
/// for reads for the returned lifetime and not written meanwhile.
pub unsafe fn slot_ref<'a>(p: *const qs_controller) -> Result<&'a Slot, Failure> {
    // SAFETY: forwarded contract.
    unsafe { marked(p)? };
    // SAFETY: marked: a whole `Slot` was written there, its tag a kind's.
    Ok(unsafe { &*p.cast::<Slot>() })
}

/// The pointer checks, the init marker and the controller's tag of a
/// storage.
///
/// # Safety
/// A non-NULL, aligned `p` must point to a readable `qs_controller`.
unsafe fn marked(p: *const qs_controller) -> Result<(), Failure> {
    check(p, c"controller")?;
    // SAFETY: checked non-NULL and aligned; readable by the contract.
    if unsafe { holds_controller(p) } {
        Ok(())
    } else {
        Err(not_initialised())
    }
}

/// The slot of a marked storage whose pointer the caller checked: the
/// steps' fast path, which takes the controller by its kind
/// ([`Slot::controller`]) once.
///
/// # Safety
/// `p` non-NULL, aligned, and valid as for [`slot`].
pub unsafe fn marked_slot<'a>(p: *mut qs_controller) -> Option<&'a mut Slot> {
    // SAFETY: forwarded contract; marked: a whole `Slot` was written there.
    unsafe { holds_controller(p.cast_const()).then(|| &mut *p.cast::<Slot>()) }
}

/// Whether the storage starts with the init marker and its controller's
/// tag is a kind's code: the bytes may then be read as a [`Slot`] (a tag
/// that is no variant's would make the enum's bytes no value at all, so
/// it is read as a plain u32 first).
///
/// # Safety
/// `p` non-NULL, aligned and readable.
unsafe fn holds_controller(p: *const qs_controller) -> bool {
    let tag = offset_of!(Slot, controller);
    // SAFETY: `Slot` fits (the assertions above); the marker and the tag
    // are u32s, aligned in the 8-aligned storage, for which any bits are a
    // value.
    unsafe {
        p.cast::<u32>().read_volatile() == MARKER
            && ControllerKind::from_code(p.cast::<u8>().add(tag).cast::<u32>().read_volatile())
                .is_some()
    }
}

/// The failure of storage that holds no controller.
pub fn not_initialised() -> Failure {
    Failure::argument(
        qs_status::QS_NOT_INITIALISED,
        c"controller",
        c"holds no controller: call qs_controller_init first",
    )
}

/// Clears the marker of a storage after a caught internal error, so that
/// a controller a panic interrupted is not used again.
///
/// # Safety
/// A non-NULL, aligned `p` must point to a writable `qs_controller`.
pub unsafe fn invalidate(p: *mut qs_controller) {
    if check(p.cast_const(), c"controller").is_ok() {
        // SAFETY: checked non-NULL and aligned; writable by the contract.
        unsafe { p.cast::<u32>().write_volatile(0) };
    }
}

/// `QS_CONTROLLER_SIZE`, the bytes of a `qs_controller`, for callers that
/// place it by hand (e.g. in a memory pool) or check the header against
/// the library.
#[no_mangle]
pub extern "C" fn qs_controller_size() -> usize {
    QS_CONTROLLER_SIZE
}

/// `QS_CONTROLLER_ALIGN`, the alignment a `qs_controller` needs.
#[no_mangle]
pub extern "C" fn qs_controller_align() -> usize {
    QS_CONTROLLER_ALIGN
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sizes `QS_CONTROLLER_SIZE`'s documentation states: a change of
    /// the core that moves them fails here, so that the header says the
    /// truth.
    #[test]
    fn every_controller_fits_and_the_sizes_are_the_documented_ones() {
        let sizes = [
            size_of::<Slot>(),
            size_of::<quadsmc_core::ProposedController32>(),
            size_of::<quadsmc_core::Sbc32>(),
            size_of::<quadsmc_core::Bsmc32>(),
            size_of::<quadsmc_core::Asmc32>(),
        ];
        assert_eq!(sizes, [940, 924, 472, 496, 568]);
        assert!(size_of::<Slot>() <= QS_CONTROLLER_SIZE);
    }

    #[test]
    fn zeroed_storage_is_not_initialised() {
        let mut storage = qs_controller {
            opaque: [0; QS_CONTROLLER_SIZE],
        };
        // SAFETY: a live, zeroed qs_controller.
        let result = unsafe { slot(&mut storage) };
        assert_eq!(
            result.err().map(|f| f.status),
            Some(qs_status::QS_NOT_INITIALISED)
        );
    }
}
