//! The `[scene]` section (name, start and stop times) and the algorithm's
//! kind and macro step.

use super::Validator;
use crate::scene::plan::AlgorithmKind;
use crate::scene::schema::SceneFile;
use crate::time::{ticks_to_seconds, Ticks};

/// What the scene's header resolved to (None where it was refused).
pub(super) struct Header {
    pub name: String,
    /// Start and stop time [ticks].
    pub start: Option<Ticks>,
    pub stop: Option<Ticks>,
    pub kind: Option<AlgorithmKind>,
    /// Macro step [ticks].
    pub step: Option<Ticks>,
}

impl Validator<'_> {
    pub(super) fn header(&mut self, file: &SceneFile) -> Header {
        let scene = file.scene.get_ref();
        let name = scene.name.get_ref().clone();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            self.err(
                scene.name.span(),
                "scene.name",
                "a scene name uses only letters, digits, '_' and '-' (it names the output folder)",
            );
        }
        let start = match &scene.start_time {
            Some(s) => self.time(s, "scene.start_time"),
            None => Some(0),
        };
        let stop = self.time(&scene.stop_time, "scene.stop_time");
        if let (Some(a), Some(b)) = (start, stop) {
            if b <= a {
                self.err(
                    scene.stop_time.span(),
                    "scene.stop_time",
                    format!(
                        "stop_time must be after start_time ({} s)",
                        ticks_to_seconds(a)
                    ),
                );
            }
        }
        let alg = file.algorithm.get_ref();
        let kind = match alg.kind.get_ref().as_str() {
            "rokkam" => Some(AlgorithmKind::Rokkam),
            "jacobi" => Some(AlgorithmKind::Jacobi),
            other => {
                self.err(
                    alg.kind.span(),
                    "algorithm.kind",
                    format!("unknown algorithm '{other}' (use \"rokkam\" or \"jacobi\")"),
                );
                None
            }
        };
        let step = self.positive_time(&alg.step, "algorithm.step");
        Header {
            name,
            start,
            stop,
            kind,
            step,
        }
    }
}
