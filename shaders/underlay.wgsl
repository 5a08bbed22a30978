// The compositor's underlays (crates/quadgait-gui/src/app/ui/underlay.rs): a texture copied into
// the viewport one texel per pixel, no filtering, no blending. The texture is in the target's own
// encoding, so the bytes arrive as they are.

@group(0) @binding(0) var source: texture_2d<f32>;

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

// One triangle covering the viewport: uv (0,0), (2,0), (0,2).
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VsOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: VsOut;
    out.position = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(source));
    let texel = vec2<i32>(min(in.uv * size, size - vec2<f32>(1.0)));
    return textureLoad(source, texel, 0);
}
