fn main() {
    // a cargo-test binary must load the same libpython as the venv, else it fails to link `_Py_Dealloc`
    pyo3_build_config::add_libpython_rpath_link_args();
}
