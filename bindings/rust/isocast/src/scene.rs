//! The scene descriptions of the renderer: lights, isosurfaces and the frame plan.
use crate::util::vec3;
use crate::{sys, LightType, Stage};
#[cfg(doc)]
use crate::{Param, Renderer};

/// One light of [`Renderer::set_lights`] (`isocast_light`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub kind: LightType,
    /// The direction the light travels ([`LightType::Directional`], need not
    /// be unit) or its world position ([`LightType::Point`]).
    pub vector: [f32; 3],
    /// Linear RGB intensity, each >= 0.
    pub color: [f32; 3],
    /// Hard shadows traced through the index.
    pub cast_shadows: bool,
}

impl Light {
    /// White light from the eye along each ray.
    pub fn headlight() -> Light {
        Light { kind: LightType::Headlight, vector: [0.0; 3], color: [1.0; 3], cast_shadows: false }
    }
    /// White light at infinity travelling along `direction`.
    pub fn directional(direction: [f32; 3]) -> Light {
        Light { kind: LightType::Directional, vector: direction, ..Light::headlight() }
    }
    /// White light at a world position.
    pub fn point(position: [f32; 3]) -> Light {
        Light { kind: LightType::Point, vector: position, ..Light::headlight() }
    }
    pub fn color(mut self, color: [f32; 3]) -> Light {
        self.color = color;
        self
    }
    pub fn shadows(mut self, cast_shadows: bool) -> Light {
        self.cast_shadows = cast_shadows;
        self
    }
    pub(crate) fn raw(&self) -> sys::isocast_light {
        sys::isocast_light {
            type_: self.kind.raw(),
            vector: vec3(self.vector),
            color: vec3(self.color),
            cast_shadows: self.cast_shadows as u32,
        }
    }
}

impl Default for Light {
    fn default() -> Light {
        Light::headlight()
    }
}

/// One isosurface of [`Renderer::set_isosurfaces`] (`isocast_isosurface`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoSurface {
    pub value: f64,
    /// 0..1.
    pub color: [f32; 3],
    /// (0, 1]: below 1 the surfaces behind show through ([`Param::MaxLayers`]).
    pub opacity: f32,
}

impl IsoSurface {
    /// [`Param::SurfaceColor`]'s default colour.
    pub const DEFAULT_COLOR: [f32; 3] = [0.9, 0.85, 0.75];

    /// An opaque isosurface of the default colour.
    pub fn new(value: f64) -> IsoSurface {
        IsoSurface { value, color: IsoSurface::DEFAULT_COLOR, opacity: 1.0 }
    }
    pub fn color(mut self, color: [f32; 3]) -> IsoSurface {
        self.color = color;
        self
    }
    pub fn opacity(mut self, opacity: f32) -> IsoSurface {
        self.opacity = opacity;
        self
    }
    pub(crate) fn raw(&self) -> sys::isocast_isosurface {
        sys::isocast_isosurface { value: self.value, color: vec3(self.color), opacity: self.opacity }
    }
}

/// What a frame with the staged settings will run (`isocast_frame_plan`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FramePlan {
    /// Bitmask of [`Stage::bit`]s (bits unknown to this crate included).
    pub stages: u32,
    pub num_isosurfaces: u32,
    pub num_lights: u32,
    pub num_shadow_lights: u32,
    pub ao_samples: u32,
    pub num_clip_planes: u32,
    pub max_layers: u32,
    /// Shadow + AO rays per shaded hit (at most).
    pub secondary_rays_per_hit: u32,
}

impl FramePlan {
    /// True if the plan runs `stage`.
    pub fn has(&self, stage: Stage) -> bool {
        self.stages & stage.bit() != 0
    }
    /// The stages this crate knows that the plan runs, lowest bit first.
    pub fn stage_list(&self) -> Vec<Stage> {
        Stage::ALL.iter().copied().filter(|&s| self.has(s)).collect()
    }
}
