//! `cargo run --bin viewer` — the desktop viewer: a thin eframe (glow) shell around
//! [`microjet::viewer::Viewer`], which holds all the UI.

use anyhow::{Result, anyhow};
use clap::Parser;
use microjet::viewer::{Viewer, ViewerConfig};
use std::path::PathBuf;

/// Browse the studies, their figures and numbers, and re-run them with other parameters.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Folder of the experiment files.
    #[arg(long, default_value = "experiments")]
    experiments: PathBuf,
    /// Folder `reproduce` wrote its results to.
    #[arg(long, default_value = "figures")]
    results: PathBuf,
    /// Folder exports are written to.
    #[arg(long, default_value = "exports")]
    export: PathBuf,
    /// Select this study at start (an id such as `fig2`).
    #[arg(long)]
    study: Option<String>,
    /// Save a screenshot of the window to this PNG once it has drawn, then quit
    /// (documentation, and checking a display works: `xvfb-run -a ... --screenshot x.png`).
    #[arg(long, value_name = "PNG")]
    screenshot: Option<PathBuf>,
}

struct App {
    viewer: Viewer,
    screenshot: Option<PathBuf>,
    frames: u32,
}

/// Frames drawn before the screenshot, so that layout and fonts have settled.
const SCREENSHOT_AFTER_FRAMES: u32 = 10;

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.viewer.ui(ui);
        let Some(path) = self.screenshot.clone() else {
            return;
        };
        self.frames += 1;
        let ctx = ui.ctx().clone();
        if self.frames == SCREENSHOT_AFTER_FRAMES {
            let closer = ctx.clone();
            ctx.request_screenshot(move |image| {
                let [w, h] = image.size;
                let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                let saved = microjet::plot::png::encode_rgba(w as u32, h as u32, &bytes)
                    .ok_or_else(|| format!("cannot encode a {w}×{h} screenshot"))
                    .and_then(|png| std::fs::write(&path, png).map_err(|e| e.to_string()));
                match saved {
                    Ok(()) => eprintln!("saved {}", path.display()),
                    Err(e) => eprintln!("error: cannot save {}: {e}", path.display()),
                }
                closer.send_viewport_cmd(egui::ViewportCommand::Close);
                closer.request_repaint();
            });
        }
        ctx.request_repaint();
    }
}

fn main() -> Result<()> {
    let args = Args::parse();
    let mut viewer = Viewer::new(ViewerConfig {
        experiments_dir: args.experiments,
        results_dir: args.results,
        export_dir: args.export,
    });
    if let Some(id) = &args.study
        && !viewer.select(id)
    {
        eprintln!("warning: no study `{id}`; showing the first one");
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("microjet viewer")
            .with_inner_size([1500.0, 950.0]),
        ..Default::default()
    };
    eframe::run_native(
        "microjet viewer",
        options,
        Box::new(|cc| {
            // The figures' palette and reference grey are chosen for white paper.
            cc.egui_ctx.set_theme(egui::Theme::Light);
            Ok(Box::new(App {
                viewer,
                screenshot: args.screenshot,
                frames: 0,
            }))
        }),
    )
    .map_err(|e| {
        anyhow!(
            "cannot open the viewer window: {e}\n\
             It needs a display (X11; e.g. `xvfb-run` on a headless machine) and OpenGL \
             (Debian: libgl1-mesa-dri, libegl1, libx11-6, libxcursor1, libxrandr2, libxi6, libxkbcommon-x11-0)."
        )
    })
}
