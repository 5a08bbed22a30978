// The compositor's underlays (crates/quadgait-gui/src/app/ui/underlay.rs): a texture copied into
// the viewport one texel per pixel, no filtering, no blending. `fs_main`: the texture is in the
// target's own encoding, so the bytes arrive as they are. `fs_encode`: an sRGB texture (read as
// linear) into a plain 8-bit target, encoded here, where the device cannot view the texture's
// bytes as plain values (no VIEW_FORMATS: WebGL2).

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

// The sRGB transfer function (IEC 61966-2-1), per channel.
fn encode_srgb(linear: vec3<f32>) -> vec3<f32> {
    let low = linear * 12.92;
    let high = 1.055 * pow(linear, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, linear <= vec3<f32>(0.0031308));
}

@fragment
fn fs_encode(in: VsOut) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(source));
    let texel = vec2<i32>(min(in.uv * size, size - vec2<f32>(1.0)));
    let c = textureLoad(source, texel, 0);
    return vec4<f32>(encode_srgb(c.rgb), c.a);
}
