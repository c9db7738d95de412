//! The tribobed orchestrator: scene schema, validation, unit backends, algorithms, observers.
