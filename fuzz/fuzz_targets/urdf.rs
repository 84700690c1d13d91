//! Any bytes → `Model::from_urdf_str`: an error (one line per independent error), or a model
//! that passes the dynamics
//! identities (`tests/common/identities.rs`: M symmetric; with M positive definite,
//! RNEA = M a + N and ABA ∘ RNEA = id). Every input the loader reads is also read by
//! `urdf_rs::read_from_string`, the reader's oracle (`tests/common/oracle.rs`): both must read
//! the same values, both refuse, or differ in one of the named, documented ways.
#![no_main]

use std::cell::Cell;
use std::sync::Once;

use libfuzzer_sys::fuzz_target;
use rbd_core::Model;

#[path = "../../tests/common/identities.rs"]
mod identities;
#[path = "../../tests/common/oracle.rs"]
mod oracle;

/// A state for the identities: (q, v, a) per joint, cycled over the joints.
const STATE: [(f64, f64, f64); 3] = [(0.3, -1.2, 0.7), (-1.1, 0.4, -1.9), (2.0, 1.5, 0.2)];

thread_local! {
    static IN_ORACLE: Cell<bool> = const { Cell::new(false) };
}
static HOOK: Once = Once::new();

/// libFuzzer's panic hook aborts at once, before `catch_unwind` can run; `urdf-rs` panics on
/// some inputs, and the oracle counts that as a refusal. Panics inside the oracle call pass
/// through silently (a panic of ours there still ends in libFuzzer's abort once it unwinds out
/// of the target); every other panic aborts as before.
fn let_the_oracle_catch_its_panics() {
    HOOK.call_once(|| {
        let abort = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_ORACLE.get() {
                abort(info);
            }
        }));
    });
}

fuzz_target!(|bytes: &[u8]| {
    let_the_oracle_catch_its_panics();
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    match Model::from_urdf_str(text) {
        Err(e) => {
            let message = e.to_string();
            let lines = e.kinds().count() + usize::from(e.omitted > 0);
            assert_eq!(message.split('\n').count(), lines, "{message:?}");
        }
        Ok(model) => {
            if let Err(why) = identities::check_dynamics(&model, &STATE) {
                panic!("{why}");
            }
        }
    }
    IN_ORACLE.set(true);
    let verdict = oracle::compare(text);
    IN_ORACLE.set(false);
    if let Err(why) = verdict {
        panic!("{why}");
    }
});
