//! cspace-map: in progress.
