// The robot scene: lit, flat-shaded STL parts, a ground plane with a metric grid, and the robot's
// shadow from one directional light (a shadow map sampled with a comparison sampler).
//
// Entry points: `vs_shadow` (depth-only pass from the light), `vs_mesh`/`fs_mesh` (the parts),
// `vs_ground` with `fs_ground` (the floor, unshadowed) or `fs_ground_shadowed` (the square around
// the robot where its shadow can fall), both generated from the vertex index: no buffer;
// `vs_blit`/`fs_blit` (copies the resolved 4x-MSAA rectangle around the robot into the frame).
// World frame: Z up, X forward, metres.

struct Globals {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    // xyz: camera position.
    camera_pos: vec4<f32>,
    // xyz: unit vector from the scene toward the light; w: ambient level.
    light_dir: vec4<f32>,
    // xy: ground centre; z: ground half extent; w: fog distance (fade to the sky colour).
    ground: vec4<f32>,
    // rgb: sky colour (what the ground fades into).
    sky: vec4<f32>,
    // xy: centre of the shadowed square of floor; z: its half extent.
    square: vec4<f32>,
    // The MSAA rectangle in frame pixels: x0, y0, width, height.
    rect: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var shadow_map: texture_depth_2d;
@group(1) @binding(1) var shadow_sampler: sampler_comparison;
// The blit pass's source: the resolved MSAA rectangle.
@group(2) @binding(0) var resolved: texture_2d<f32>;

struct Instance {
    @location(2) model_0: vec4<f32>,
    @location(3) model_1: vec4<f32>,
    @location(4) model_2: vec4<f32>,
    @location(5) model_3: vec4<f32>,
    @location(6) colour: vec4<f32>,
};

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
};

fn model_of(i: Instance) -> mat4x4<f32> {
    return mat4x4<f32>(i.model_0, i.model_1, i.model_2, i.model_3);
}

@vertex
fn vs_shadow(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>, inst: Instance) -> @builtin(position) vec4<f32> {
    let world = model_of(inst) * vec4<f32>(position, 1.0);
    return globals.light_view_proj * world;
}

@vertex
fn vs_mesh(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>, inst: Instance) -> MeshOut {
    let model = model_of(inst);
    let world = model * vec4<f32>(position, 1.0);
    var out: MeshOut;
    out.clip = globals.view_proj * world;
    out.world = world.xyz;
    // Rigid transforms only (no scale), so the model's rotation transforms normals.
    out.normal = (model * vec4<f32>(normal, 0.0)).xyz;
    out.colour = inst.colour.rgb;
    return out;
}

// Fraction of light reaching `world` (1 = lit): 4 comparison taps, each bilinear in hardware,
// so a 4×4-texel footprint in one pass of 4 samples.
fn lit_fraction(world: vec3<f32>) -> f32 {
    let p = globals.light_view_proj * vec4<f32>(world, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || ndc.z > 1.0) {
        return 1.0;
    }
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2<f32>(-0.5, -0.5) * texel, ndc.z);
    sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2<f32>(0.5, -0.5) * texel, ndc.z);
    sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2<f32>(-0.5, 0.5) * texel, ndc.z);
    sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2<f32>(0.5, 0.5) * texel, ndc.z);
    return sum * 0.25;
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let l = globals.light_dir.xyz;
    let ambient = globals.light_dir.w;
    let diffuse = max(dot(n, l), 0.0) * lit_fraction(in.world);
    // A little Blinn-Phong so the parts read as solid plastic and metal.
    let v = normalize(globals.camera_pos.xyz - in.world);
    let h = normalize(l + v);
    let spec = pow(max(dot(n, h), 0.0), 32.0) * 0.25 * step(0.0, dot(n, l));
    // Hemisphere ambient: faces pointing down get less.
    let hemi = ambient * (0.75 + 0.25 * n.z);
    let rgb = in.colour * (hemi + (1.0 - ambient) * diffuse) + vec3<f32>(spec);
    return vec4<f32>(rgb, 1.0);
}

struct GroundOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_ground(@builtin(vertex_index) index: u32, @builtin(instance_index) which: u32) -> GroundOut {
    // Two triangles covering a square: instance 0 the whole floor (half extent `ground.z` around
    // `ground.xy`), instance 1 the shadowed square.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let c = corners[index];
    var centre = globals.ground.xy;
    var half = globals.ground.z;
    if (which == 1u) {
        centre = globals.square.xy;
        half = globals.square.z;
    }
    let world = vec3<f32>(centre + c * half, 0.0);
    var out: GroundOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    return out;
}

// Anti-aliased grid line of spacing `cell_m`, `width_px` pixels wide.
fn grid_line(xy: vec2<f32>, cell_m: f32, width_px: f32) -> f32 {
    let g = xy / cell_m;
    let d = fwidth(g);
    let dist = abs(fract(g - 0.5) - 0.5) / max(d, vec2<f32>(1e-6));
    let line = 1.0 - min(min(dist.x, dist.y) / width_px, 1.0);
    return line;
}

fn ground_colour(world: vec3<f32>, lit: f32) -> vec4<f32> {
    let xy = world.xy;
    // Metric grid: 10 cm cells, a stronger line every metre; a faint 1 m checker underneath so
    // distance travelled reads even where lines merge in the distance.
    let minor = grid_line(xy, 0.1, 1.0);
    let major = grid_line(xy, 1.0, 1.6);
    let cell = floor(xy);
    let checker = f32((i32(cell.x) + i32(cell.y)) & 1);
    var base = mix(vec3<f32>(0.78, 0.78, 0.76), vec3<f32>(0.72, 0.72, 0.70), checker);
    base = mix(base, vec3<f32>(0.52, 0.52, 0.50), minor * 0.6);
    base = mix(base, vec3<f32>(0.30, 0.30, 0.29), major);
    let ambient = globals.light_dir.w;
    let diffuse = max(globals.light_dir.z, 0.0) * lit;
    let rgb = base * (ambient + (1.0 - ambient) * diffuse);
    let dist = distance(globals.camera_pos.xyz, world);
    let fog = clamp(dist / globals.ground.w, 0.0, 1.0);
    return vec4<f32>(mix(rgb, globals.sky.rgb, fog * fog), 1.0);
}

// The floor where no shadow can fall: no shadow-map lookups (most of the frame's pixels).
@fragment
fn fs_ground(in: GroundOut) -> @location(0) vec4<f32> {
    return ground_colour(in.world, 1.0);
}

@fragment
fn fs_ground_shadowed(in: GroundOut) -> @location(0) vec4<f32> {
    return ground_colour(in.world, lit_fraction(in.world));
}

// A full-screen triangle; the viewport limits it to the MSAA rectangle.
@vertex
fn vs_blit(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_blit(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(floor(pos.xy - globals.rect.xy));
    return textureLoad(resolved, texel, 0);
}
