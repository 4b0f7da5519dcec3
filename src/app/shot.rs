//! The whole viewer, interface and scene, drawn without a window: for the golden image of the full UI, for
//! scripted documentation pictures and for anyone without a display.

use super::ui_paint::{UiFrame, UiPainter};
use super::viewer::Viewer;
use crate::render::{Frame, GpuContext, HEADLESS_FORMAT, Headless, RenderError, render_offscreen_with};

/// An egui context and painter of its own, drawing a [`Viewer`] offscreen.
pub struct UiShooter {
    egui: egui::Context,
    painter: UiPainter,
}

impl UiShooter {
    /// A shooter drawing into [`HEADLESS_FORMAT`] textures of `ctx`'s device.
    pub fn new(ctx: &GpuContext) -> Self {
        let egui = egui::Context::default();
        super::panel::setup(&egui);
        Self { egui, painter: UiPainter::new(ctx, HEADLESS_FORMAT) }
    }

    /// Lays out `viewer`'s interface at `width` × `height` with a fixed clock and no input, and draws it over the
    /// scene. Deterministic for a settled viewer (no background work), so it can be a golden image.
    pub fn render(
        &mut self,
        gpu: &mut Headless,
        viewer: &mut Viewer,
        width: u32,
        height: u32,
    ) -> Result<Frame, RenderError> {
        viewer.set_viewport(glam::Vec2::new(width as f32, height as f32));
        let input = || egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(width as f32, height as f32))),
            time: Some(0.0),
            ..Default::default()
        };
        // The first pass sizes text and panels; the second lays them out settled, as a window shows them.
        let mut frames = Vec::new();
        for _ in 0..2 {
            let output = self.egui.run_ui(input(), |ui| viewer.ui(ui));
            self.painter.update_textures(&gpu.ctx, &output.textures_delta);
            let jobs = self.egui.tessellate(output.shapes, output.pixels_per_point);
            frames.push((UiFrame { jobs, pixels_per_point: output.pixels_per_point }, output.textures_delta));
        }
        let scene = viewer.scene();
        let Some((ui, _)) = frames.last() else { return Err(RenderError::Readback("no interface frame".into())) };
        let Headless { ctx, renderer, .. } = gpu;
        let (frame, _) = render_offscreen_with(ctx, renderer, &scene, width, height, |view| {
            self.painter.paint(ctx, view, (width, height), ui);
        })?;
        for (_, mut delta) in frames {
            self.painter.free_textures(&delta);
            // Applied above; egui checks in debug builds that none is dropped unapplied.
            delta.clear();
        }
        Ok(frame)
    }
}
