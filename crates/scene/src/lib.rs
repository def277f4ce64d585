//! cspace-scene: in progress.
