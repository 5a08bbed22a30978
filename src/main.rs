//! The `quadgait` binary: everything is in the library; see `quadgait::cli`.

fn main() -> std::process::ExitCode {
    quiet_mesa_device_select();
    quadgait::cli::main()
}

/// Mesa's Vulkan device-select layer connects to Wayland to find the display's GPU and, where
/// there is no session (`XDG_RUNTIME_DIR` unset: CI, ssh, a container), prints two
/// "XDG_RUNTIME_DIR is invalid" lines on every start. Without a session there is no display GPU
/// to prefer, so the layer is turned off (wgpu chooses the adapter either way).
#[allow(unsafe_code)]
fn quiet_mesa_device_select() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("NODEVICE_SELECT").is_none()
    {
        // SAFETY: the first thing `main` does, before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}
