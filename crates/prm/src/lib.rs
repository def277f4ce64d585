//! cspace-prm: in progress.
