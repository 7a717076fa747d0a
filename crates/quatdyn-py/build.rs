fn main() {
    // the cargo-test binary must load the venv's libpython (toolchain note 3)
    pyo3_build_config::add_libpython_rpath_link_args();
}
