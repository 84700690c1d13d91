//! The instruction set the recursions run with, chosen once at run time.
//!
//! The workspace is built for generic x86-64, whose SSE2 arithmetic instructions overwrite one
//! of their operands: a third of the instructions of a composite-inertia transform were
//! register copies (`movapd`) kept for the next use of an operand. The entry points where it
//! measured faster (CRBA, RNEA and its variants, forward kinematics with and without
//! velocities; not ABA, 5 % slower so) are therefore `dispatched!`: on a CPU with AVX2 they
//! run a copy of their body compiled with `#[target_feature(enable = "avx2")]` (three-operand
//! VEX forms, 256-bit vectors where the compiler finds four independent lanes), otherwise the
//! baseline copy.
//!
//! Both copies do the same IEEE-754 operations in the same order: AVX2 alone does not enable
//! fused multiply-add, and Rust never contracts a product and a sum into one, so every result
//! is equal bit for bit whichever copy runs (`tests/identities.rs` forces the baseline
//! with [`set_instruction_set`] and compares). One relaxed atomic load per call chooses;
//! nothing is dispatched per body.
//!
//! The environment variable `RBD_INSTRUCTION_SET=baseline` keeps a process on the baseline
//! from the start: for tools that do not decode every AVX instruction (valgrind 3.19 stops at
//! some VEX forms) and for measuring what the AVX2 copies gain.

use std::sync::atomic::{AtomicU8, Ordering};

/// The instruction set of the recursions' arithmetic ([`instruction_set`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum InstructionSet {
    /// The build's own target (SSE2 on generic x86-64).
    Baseline,
    /// x86-64 with AVX2 (detected at run time).
    Avx2,
}

const UNSET: u8 = 0;
const BASELINE: u8 = 1;
const AVX2: u8 = 2;

/// The chosen set; `UNSET` until the first call detects it.
static CHOSEN: AtomicU8 = AtomicU8::new(UNSET);

/// The instruction set the recursions run with: [`InstructionSet::Avx2`] where the CPU has
/// it, unless [`set_instruction_set`] or `RBD_INSTRUCTION_SET=baseline` asked for the
/// baseline.
pub fn instruction_set() -> InstructionSet {
    match chosen() {
        AVX2 => InstructionSet::Avx2,
        _ => InstructionSet::Baseline,
    }
}

/// Restricts the recursions to `set` for the whole process, or lifts the restriction with
/// [`InstructionSet::Avx2`] (used only where the CPU has it, whatever the environment says).
/// For tests and benchmarks: the results do not depend on it. Returns the set now in use.
pub fn set_instruction_set(set: InstructionSet) -> InstructionSet {
    let level = match set {
        InstructionSet::Baseline => BASELINE,
        InstructionSet::Avx2 => cpu_level(),
    };
    CHOSEN.store(level, Ordering::Relaxed);
    instruction_set()
}

#[inline(always)]
fn chosen() -> u8 {
    match CHOSEN.load(Ordering::Relaxed) {
        UNSET => {
            let level = detect();
            CHOSEN.store(level, Ordering::Relaxed);
            level
        }
        level => level,
    }
}

/// AVX2 where the CPU has it and `RBD_INSTRUCTION_SET` is not `baseline`.
fn detect() -> u8 {
    if std::env::var_os("RBD_INSTRUCTION_SET").is_some_and(|v| v == "baseline") {
        return BASELINE;
    }
    cpu_level()
}

/// AVX2 where the CPU has it.
fn cpu_level() -> u8 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        return AVX2;
    }
    BASELINE
}

/// Whether the recursions run their AVX2 copies (one relaxed atomic load).
#[inline(always)]
pub(crate) fn uses_avx2() -> bool {
    chosen() == AVX2
}

/// `dispatched!(fn name(args) -> R = body);` defines `fn name(args) -> R`, which runs the
/// `#[inline(always)]` function `body` (same arguments) compiled for AVX2 where the CPU has it
/// and for the baseline otherwise (see the module docs). `body` is inlined whole into each
/// copy: a closure would not be (it stays one baseline function both copies call).
macro_rules! dispatched {
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $body:path;) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2")]
            fn avx2($($arg: $ty),*) $(-> $ret)? {
                $body($($arg),*)
            }
            #[cfg(target_arch = "x86_64")]
            if $crate::instruction_set::uses_avx2() {
                // SAFETY: the CPU has AVX2 (detected by `instruction_set`).
                return unsafe { avx2($($arg),*) };
            }
            $body($($arg),*)
        }
    };
}
