//! VTK field snapshots: one ImageData file (.vti, ASCII XML) per snapshot with
//! the fields as cell data, and a .pvd collection listing them with their
//! times, which ParaView opens as a time series. The x-z plane of the grid
//! maps to VTK's x-y plane; arrays `[nphase, nz, nx]` become one cell array
//! per phase (`alpha_s_0`, `alpha_s_1`, ...).

use super::{due, Observer, Sample};
use crate::error::RunError;
use crate::scene::plan::{GridPlan, VtkPlan};
use crate::time::{ticks_to_seconds, Ticks};
use atomic_write::write_atomic;
use fmu_glue::state_bytes::{StateReader, StateWriter};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A snapshot writer.
pub struct VtkObserver {
    dir: PathBuf,
    name: String,
    /// Variable short names and slots.
    fields: Vec<(String, usize)>,
    grid: GridPlan,
    every: Option<Ticks>,
    next: Option<Ticks>,
    /// (time [ticks], file name) of each snapshot written.
    written: Vec<(Ticks, String)>,
    last_t: Ticks,
    /// The first variable's name and unit, and the image files asked for.
    image_var: String,
    image_unit: Option<String>,
    png: Option<String>,
    gif: Option<String>,
    /// (time, first variable summed over phases) of each snapshot, for the images.
    frames: Vec<(Ticks, Vec<f64>)>,
}

impl VtkObserver {
    /// A writer for `plan` in `dir`; `image_unit` is the first variable's
    /// unit (the colour bar's of the PNG and GIF).
    pub fn new(
        plan: &VtkPlan,
        dir: &Path,
        slots: Vec<usize>,
        start: Ticks,
        image_unit: Option<String>,
    ) -> Self {
        let fields = plan
            .variables
            .iter()
            .zip(slots)
            .map(|(v, s)| (v.name.replace('.', "_"), s))
            .collect();
        Self {
            dir: dir.to_path_buf(),
            name: plan.name.clone(),
            fields,
            grid: plan.grid,
            every: plan.every,
            next: plan.every.map(|e| start + e),
            written: vec![],
            last_t: start,
            image_var: plan
                .variables
                .first()
                .map(|v| v.name.clone())
                .unwrap_or_default(),
            image_unit,
            png: plan.png.clone(),
            gif: plan.gif.clone(),
            frames: vec![],
        }
    }

    fn keep_frame(&mut self, s: &Sample) {
        if self.png.is_none() && self.gif.is_none() {
            return;
        }
        let Some((_, slot)) = self.fields.first() else {
            return;
        };
        let cells = self.grid.nx * self.grid.nz;
        let v = s.exchange.get(*slot);
        let mut sum = vec![0.0; cells];
        for layer in v.chunks(cells.max(1)) {
            for (a, b) in sum.iter_mut().zip(layer) {
                *a += b;
            }
        }
        self.frames.push((s.t, sum));
    }

    fn heatmap(&self, t: Ticks, values: &[f64]) -> viz::Heatmap {
        super::snapshot::field_heatmap(
            &self.grid,
            &self.image_var,
            self.image_unit.as_deref(),
            t,
            values,
        )
    }

    /// Writes the PNG and GIF asked for; problems become warnings.
    fn images(&self) -> (Vec<PathBuf>, Vec<String>) {
        let (mut files, mut warnings) = (vec![], vec![]);
        let opts = viz::HeatmapOptions {
            colormap: viz::colormap::Colormap::Viridis,
            ..Default::default()
        };
        if let (Some(png), Some((t, v))) = (&self.png, self.frames.last()) {
            let path = self.dir.join(png);
            match viz::write_heatmap_png_with(&path, &self.heatmap(*t, v), &opts) {
                Ok(()) => files.push(path),
                Err(e) => warnings.push(format!("{}: {e}", path.display())),
            }
        }
        if let Some(gif) = &self.gif {
            let path = self.dir.join(gif);
            let frames: Vec<viz::Heatmap> = self
                .frames
                .iter()
                .map(|(t, v)| self.heatmap(*t, v))
                .collect();
            let small = viz::HeatmapOptions {
                height: 480,
                ..opts
            };
            match viz::write_heatmap_gif(&path, &frames, &small, 10) {
                Ok(()) => files.push(path),
                Err(e) => warnings.push(format!("{}: {e}", path.display())),
            }
        }
        (files, warnings)
    }

    fn snapshot(&mut self, s: &Sample) -> Result<(), RunError> {
        let file = format!("{}_{:06}.vti", self.name, self.written.len());
        let text = vti(&self.grid, &self.fields, s);
        write_atomic(&self.dir.join(&file), text.as_bytes())?;
        self.written.push((s.t, file));
        self.last_t = s.t;
        self.keep_frame(s);
        Ok(())
    }
}

/// The .vti text of one snapshot.
pub fn vti(g: &GridPlan, fields: &[(String, usize)], s: &Sample) -> String {
    let cells = g.nx * g.nz;
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(
        out,
        "  <ImageData WholeExtent=\"0 {} 0 {} 0 0\" Origin=\"{:e} {:e} 0\" Spacing=\"{:e} {:e} 1\">",
        g.nx, g.nz, g.x0, g.z0, g.dx, g.dz
    );
    let _ = writeln!(out, "    <FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:e}</DataArray></FieldData>", ticks_to_seconds(s.t));
    let _ = writeln!(out, "    <Piece Extent=\"0 {} 0 {} 0 0\">", g.nx, g.nz);
    let _ = writeln!(out, "      <CellData>");
    for (name, slot) in fields {
        let v = s.exchange.get(*slot);
        let layers = v.len() / cells.max(1);
        for p in 0..layers {
            let label = if layers > 1 {
                format!("{name}_{p}")
            } else {
                name.clone()
            };
            let _ = writeln!(
                out,
                "        <DataArray type=\"Float64\" Name=\"{label}\" format=\"ascii\">"
            );
            for row in v[p * cells..(p + 1) * cells].chunks(g.nx.max(1)) {
                let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
                let _ = writeln!(out, "          {}", line.join(" "));
            }
            let _ = writeln!(out, "        </DataArray>");
        }
    }
    let _ = writeln!(out, "      </CellData>");
    let _ = writeln!(out, "    </Piece>");
    let _ = writeln!(out, "  </ImageData>");
    let _ = writeln!(out, "</VTKFile>");
    out
}

/// The .pvd collection text.
pub fn pvd(written: &[(Ticks, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, f) in written {
        let _ = writeln!(
            out,
            "    <DataSet timestep=\"{:e}\" part=\"0\" file=\"{f}\"/>",
            ticks_to_seconds(*t)
        );
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    out
}

impl Observer for VtkObserver {
    fn start(&mut self, s: &Sample) -> Result<(), RunError> {
        self.snapshot(s)
    }
    fn observe(&mut self, s: &Sample) -> Result<(), RunError> {
        let take = match self.every {
            Some(_) => due(&mut self.next, self.every, s.t),
            None => false,
        };
        if take || (s.last && self.last_t != s.t) {
            self.snapshot(s)?;
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(Vec<PathBuf>, Vec<String>), RunError> {
        let pvd_path = self.dir.join(format!("{}.pvd", self.name));
        write_atomic(&pvd_path, pvd(&self.written).as_bytes())?;
        let mut files: Vec<PathBuf> = self.written.iter().map(|(_, f)| self.dir.join(f)).collect();
        files.push(pvd_path);
        let (images, warnings) = self.images();
        files.extend(images);
        Ok((files, warnings))
    }
    fn save(&mut self) -> Result<Vec<u8>, RunError> {
        let mut w = StateWriter::new();
        w.u64(self.next.unwrap_or(u64::MAX));
        w.u64(self.last_t);
        w.u64(self.written.len() as u64);
        for (t, f) in &self.written {
            w.u64(*t);
            w.str(f);
        }
        w.u64(self.frames.len() as u64);
        for (t, v) in &self.frames {
            w.u64(*t);
            w.f64s(v);
        }
        Ok(w.finish())
    }
    fn restore(&mut self, state: &[u8]) -> Result<(), RunError> {
        let path = self.dir.join(&self.name);
        let bad = |e: fmu_glue::UnitError| RunError::Checkpoint {
            path: path.clone(),
            message: e.to_string(),
        };
        let mut r = StateReader::new(state);
        let next = r.u64().map_err(bad)?;
        let last = r.u64().map_err(bad)?;
        let n = r.u64().map_err(bad)?;
        let mut written = Vec::new();
        for _ in 0..n {
            let t = r.u64().map_err(bad)?;
            let f = r.str().map_err(bad)?;
            written.push((t, f));
        }
        let n = r.u64().map_err(bad)?;
        let mut frames = Vec::new();
        for _ in 0..n {
            let t = r.u64().map_err(bad)?;
            frames.push((t, r.f64s(None).map_err(bad)?));
        }
        r.finish().map_err(bad)?;
        self.frames = frames;
        self.next = if next == u64::MAX { None } else { Some(next) };
        self.last_t = last;
        self.written = written;
        // Snapshots past the checkpoint belong to the earlier run's later
        // part: the continued run rewrites those it reaches, and none may stay
        // stale if it stops sooner.
        let mut k = self.written.len();
        loop {
            let stale = self.dir.join(format!("{}_{:06}.vti", self.name, k));
            if std::fs::remove_file(&stale).is_err() {
                break;
            }
            k += 1;
        }
        Ok(())
    }
}
