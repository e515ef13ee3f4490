//! The C enums as Rust enums.
use crate::sys;
#[cfg(doc)]
use crate::{FramePlan, Light};

/// C enums cross as integers; each Rust enum lists the values this crate knows,
/// with `raw()` and `from_raw()` (None for a value from a newer library).
macro_rules! c_enum {
    ($(#[$m:meta])* pub enum $name:ident { $($(#[$vm:meta])* $v:ident = $c:path),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(i32)]
        #[non_exhaustive]
        pub enum $name { $($(#[$vm])* $v = $c),* }
        impl $name {
            /// Every value this crate knows, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$v),*];
            /// The C value.
            pub fn raw(self) -> i32 { self as i32 }
            /// The value for a C integer; None if this crate does not know it.
            pub fn from_raw(v: i32) -> Option<Self> {
                $(if v == $c { return Some($name::$v); })*
                None
            }
        }
    };
}

c_enum! {
    /// `isocast_scalar_type`: the type of the samples.
    pub enum ScalarType {
        U8 = sys::ISOCAST_SCALAR_U8, U16 = sys::ISOCAST_SCALAR_U16, I16 = sys::ISOCAST_SCALAR_I16,
        F32 = sys::ISOCAST_SCALAR_F32, F64 = sys::ISOCAST_SCALAR_F64,
    }
}

impl ScalarType {
    /// Bytes per sample (`isocast_scalar_size`).
    pub fn size(self) -> usize {
        unsafe { sys::isocast_scalar_size(self.raw()) }
    }
}

c_enum! {
    /// `isocast_endian`: the byte order of a raw file.
    pub enum Endian {
        Native = sys::ISOCAST_ENDIAN_NATIVE, Little = sys::ISOCAST_ENDIAN_LITTLE, Big = sys::ISOCAST_ENDIAN_BIG,
    }
}

c_enum! {
    /// `isocast_generator`: the built-in procedural volumes.
    pub enum Generator {
        /// fM = 6, alpha = 0.25 on [-1,1]^3; iso 0.5.
        MarschnerLobb = sys::ISOCAST_GEN_MARSCHNER_LOBB,
        /// R - |p - c| in voxels; iso 0.
        Sphere = sys::ISOCAST_GEN_SPHERE,
        /// r - distance to the core circle; iso 0.
        Torus = sys::ISOCAST_GEN_TORUS,
        /// 1 - |p - c| / R: each isovalue a sphere.
        NestedSpheres = sys::ISOCAST_GEN_NESTED_SPHERES,
        /// Mixing layer: a noise-displaced plane, 8-bit; uses the seed.
        Turbulence = sys::ISOCAST_GEN_TURBULENCE,
        /// A CT-like head, 16-bit: skin at 500, bone at 1500; uses the seed.
        HeadPhantom = sys::ISOCAST_GEN_HEAD_PHANTOM,
    }
}

c_enum! {
    /// `isocast_param`: the renderer's parameters, each with one type (see the header).
    pub enum Param {
        /// float or double.
        Isovalue = sys::ISOCAST_PARAM_ISOVALUE,
        /// int, 1..16384.
        ImageWidth = sys::ISOCAST_PARAM_IMAGE_WIDTH,
        /// int, 1..16384.
        ImageHeight = sys::ISOCAST_PARAM_IMAGE_HEIGHT,
        /// int, 0 = online CPUs.
        NumThreads = sys::ISOCAST_PARAM_NUM_THREADS,
        /// int, [`RenderMode`].
        RenderMode = sys::ISOCAST_PARAM_RENDER_MODE,
        /// int, bitmask of [`Channel::bit`].
        Channels = sys::ISOCAST_PARAM_CHANNELS,
        /// int, 8 or 16; 0 = the mode's default.
        TileSize = sys::ISOCAST_PARAM_TILE_SIZE,
        /// int, 1..1024.
        HybridK = sys::ISOCAST_PARAM_HYBRID_K,
        /// int, 1, 2 or 4.
        HybridPacket = sys::ISOCAST_PARAM_HYBRID_PACKET,
        /// int, 0 off, 1 auto.
        HybridAdaptive = sys::ISOCAST_PARAM_HYBRID_ADAPTIVE,
        /// int, [`Curve`].
        TileCurve = sys::ISOCAST_PARAM_TILE_CURVE,
        /// int, [`Schedule`].
        Schedule = sys::ISOCAST_PARAM_SCHEDULE,
        /// vec3, world.
        CameraEye = sys::ISOCAST_PARAM_CAMERA_EYE,
        /// vec3, world.
        CameraTarget = sys::ISOCAST_PARAM_CAMERA_TARGET,
        /// vec3, world.
        CameraUp = sys::ISOCAST_PARAM_CAMERA_UP,
        /// float, degrees, (0, 180).
        CameraFovy = sys::ISOCAST_PARAM_CAMERA_FOVY,
        /// int, [`Projection`].
        CameraProjection = sys::ISOCAST_PARAM_CAMERA_PROJECTION,
        /// float, > 0.
        CameraOrthoHeight = sys::ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT,
        /// int, [`NormalMethod`].
        NormalMethod = sys::ISOCAST_PARAM_NORMAL_METHOD,
        /// vec3, linear 0..1.
        SurfaceColor = sys::ISOCAST_PARAM_SURFACE_COLOR,
        /// vec3, 0..1.
        BackgroundColor = sys::ISOCAST_PARAM_BACKGROUND_COLOR,
        /// float, 0..1.
        Ambient = sys::ISOCAST_PARAM_AMBIENT,
        /// int, [`Accuracy`]: sets IntersectMethod and IntersectSteps.
        Accuracy = sys::ISOCAST_PARAM_ACCURACY,
        /// int, [`IntersectMethod`].
        IntersectMethod = sys::ISOCAST_PARAM_INTERSECT_METHOD,
        /// int, 0..64.
        IntersectSteps = sys::ISOCAST_PARAM_INTERSECT_STEPS,
        /// int, [`Precision`].
        Precision = sys::ISOCAST_PARAM_PRECISION,
        /// float, Blinn-Phong strength, 0 = off.
        Specular = sys::ISOCAST_PARAM_SPECULAR,
        /// float, the specular exponent, default 32.
        Shininess = sys::ISOCAST_PARAM_SHININESS,
        /// int, 0 = off, else 1..256 ambient-occlusion rays per hit.
        AoSamples = sys::ISOCAST_PARAM_AO_SAMPLES,
        /// float, world length of the AO rays (> 0).
        AoRadius = sys::ISOCAST_PARAM_AO_RADIUS,
        /// int, seed of the stratified AO rays.
        AoSeed = sys::ISOCAST_PARAM_AO_SEED,
        /// int, 1..16: translucent layers composited front to back, default 4.
        MaxLayers = sys::ISOCAST_PARAM_MAX_LAYERS,
        /// int, 1 = clip to ClipBoxMin..ClipBoxMax.
        ClipBox = sys::ISOCAST_PARAM_CLIP_BOX,
        /// vec3, world.
        ClipBoxMin = sys::ISOCAST_PARAM_CLIP_BOX_MIN,
        /// vec3, world.
        ClipBoxMax = sys::ISOCAST_PARAM_CLIP_BOX_MAX,
        /// int, 1 (default) = show the cut face of the solid where a clip cuts it.
        ClipCap = sys::ISOCAST_PARAM_CLIP_CAP,
        /// float, world distance where depth cueing starts; off unless FogEnd > FogStart.
        FogStart = sys::ISOCAST_PARAM_FOG_START,
        /// float, world distance of full fog.
        FogEnd = sys::ISOCAST_PARAM_FOG_END,
        /// vec3, 0..1.
        FogColor = sys::ISOCAST_PARAM_FOG_COLOR,
        /// vec3: the bottom colour of the background gradient.
        BackgroundBottom = sys::ISOCAST_PARAM_BACKGROUND_BOTTOM,
        /// int, 0 (default) or 1: an opaque gradient behind the surfaces.
        BackgroundGradient = sys::ISOCAST_PARAM_BACKGROUND_GRADIENT,
    }
}

c_enum! {
    /// `isocast_render_mode`.
    pub enum RenderMode { Standard = sys::ISOCAST_MODE_STANDARD, Hybrid = sys::ISOCAST_MODE_HYBRID }
}

c_enum! {
    /// `isocast_schedule`: how the hybrid Phase II work is shared by threads.
    pub enum Schedule {
        Groups = sys::ISOCAST_SCHEDULE_GROUPS, Static = sys::ISOCAST_SCHEDULE_STATIC,
        Dynamic = sys::ISOCAST_SCHEDULE_DYNAMIC,
    }
}

c_enum! {
    /// `isocast_curve`: the order of the hybrid Phase II tiles.
    pub enum Curve { Morton = sys::ISOCAST_CURVE_MORTON, Hilbert = sys::ISOCAST_CURVE_HILBERT }
}

c_enum! {
    /// `isocast_param_type`: which setter a parameter takes ([`Param::info`]).
    pub enum ParamType {
        Int = sys::ISOCAST_PARAM_TYPE_INT, Float = sys::ISOCAST_PARAM_TYPE_FLOAT, Vec3 = sys::ISOCAST_PARAM_TYPE_VEC3,
    }
}

impl Param {
    /// The parameter's type and documented range, from the library
    /// (`isocast_param_info`): bounds may be exclusive or infinite.
    pub fn info(self) -> crate::Result<(ParamType, f64, f64)> {
        let (mut ty, mut lo, mut hi) = (0, 0.0, 0.0);
        crate::error::check(unsafe { sys::isocast_param_info(self.raw(), &mut ty, &mut lo, &mut hi) })?;
        let ty = ParamType::from_raw(ty).ok_or_else(|| {
            crate::Error::local(sys::ISOCAST_ERR_UNSUPPORTED, format!("parameter type {ty} is unknown"))
        })?;
        Ok((ty, lo, hi))
    }
}

c_enum! {
    /// `isocast_projection`.
    pub enum Projection {
        Perspective = sys::ISOCAST_PROJECTION_PERSPECTIVE, Orthographic = sys::ISOCAST_PROJECTION_ORTHOGRAPHIC,
    }
}

c_enum! {
    /// `isocast_normal_method`.
    pub enum NormalMethod {
        Central = sys::ISOCAST_NORMAL_CENTRAL, Forward = sys::ISOCAST_NORMAL_FORWARD,
        Analytic = sys::ISOCAST_NORMAL_ANALYTIC, InterpCd = sys::ISOCAST_NORMAL_INTERP_CD,
    }
}

c_enum! {
    /// `isocast_accuracy`: named accuracy levels.
    pub enum Accuracy {
        Fast = sys::ISOCAST_ACCURACY_FAST, Balanced = sys::ISOCAST_ACCURACY_BALANCED,
        Exact = sys::ISOCAST_ACCURACY_EXACT,
    }
}

c_enum! {
    /// `isocast_intersect_method`.
    pub enum IntersectMethod {
        Linear = sys::ISOCAST_INTERSECT_LINEAR, Neubauer = sys::ISOCAST_INTERSECT_NEUBAUER,
        Marmitt = sys::ISOCAST_INTERSECT_MARMITT,
    }
}

c_enum! {
    /// `isocast_precision`.
    pub enum Precision { Float = sys::ISOCAST_PRECISION_FLOAT, Double = sys::ISOCAST_PRECISION_DOUBLE }
}

c_enum! {
    /// `isocast_channel`: the per-pixel outputs of a frame.
    pub enum Channel {
        /// RGBA8.
        Color = sys::ISOCAST_CHANNEL_COLOR,
        /// f32 ray distance, +inf: no hit.
        Depth = sys::ISOCAST_CHANNEL_DEPTH,
        /// 3 x f32 unit normal facing the eye, 0: no hit.
        Normal = sys::ISOCAST_CHANNEL_NORMAL,
        /// u32 linear cell index, u32::MAX: no hit.
        Cell = sys::ISOCAST_CHANNEL_CELL,
        /// 3 x f32 world position of the hit, 0: no hit.
        Position = sys::ISOCAST_CHANNEL_POSITION,
        /// i32 index of the isosurface hit first, -1: no hit.
        SurfaceId = sys::ISOCAST_CHANNEL_SURFACE_ID,
        /// u8, 1 where a surface was hit, else 0.
        HitMask = sys::ISOCAST_CHANNEL_HIT_MASK,
        /// 3 x f64 world position of the hit, 0: no hit.
        Position64 = sys::ISOCAST_CHANNEL_POSITION64,
    }
}

impl Channel {
    /// The channel's bit in [`Param::Channels`] (`ISOCAST_CHANNEL_BIT`).
    pub fn bit(self) -> i32 {
        sys::ISOCAST_CHANNEL_BIT(self.raw())
    }
    /// Bytes per pixel (`isocast_channel_pixel_size`).
    pub fn pixel_size(self) -> usize {
        unsafe { sys::isocast_channel_pixel_size(self.raw()) }
    }
}

c_enum! {
    /// `isocast_light_type`: what a [`Light`]'s `vector` means.
    pub enum LightType {
        /// From the eye, along each ray (`vector` unused).
        Headlight = sys::ISOCAST_LIGHT_HEADLIGHT,
        /// `vector`: the direction the light travels.
        Directional = sys::ISOCAST_LIGHT_DIRECTIONAL,
        /// `vector`: the light's world position.
        Point = sys::ISOCAST_LIGHT_POINT,
    }
}

c_enum! {
    /// `isocast_stage`: one bit of [`FramePlan::stages`].
    pub enum Stage {
        /// Primary rays.
        Trace = sys::ISOCAST_STAGE_TRACE,
        /// The several-isovalue traversal.
        MultiIso = sys::ISOCAST_STAGE_MULTI_ISO,
        /// Translucent layers composited.
        Layers = sys::ISOCAST_STAGE_LAYERS,
        /// Clip planes or box.
        Clip = sys::ISOCAST_STAGE_CLIP,
        /// Capped cut faces.
        Cap = sys::ISOCAST_STAGE_CAP,
        /// Normals at hits.
        Normals = sys::ISOCAST_STAGE_NORMALS,
        /// Colour shading.
        Shade = sys::ISOCAST_STAGE_SHADE,
        /// Lights other than the one headlight.
        Lights = sys::ISOCAST_STAGE_LIGHTS,
        Specular = sys::ISOCAST_STAGE_SPECULAR,
        /// Shadow rays.
        Shadows = sys::ISOCAST_STAGE_SHADOWS,
        /// Ambient-occlusion rays.
        Ao = sys::ISOCAST_STAGE_AO,
        Fog = sys::ISOCAST_STAGE_FOG,
        /// Background gradient.
        Gradient = sys::ISOCAST_STAGE_GRADIENT,
    }
}

impl Stage {
    /// The stage's bit in [`FramePlan::stages`].
    pub fn bit(self) -> u32 {
        self.raw() as u32
    }
}
