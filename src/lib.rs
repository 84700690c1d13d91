pub use rbd_core as core;
