fn main() {
    let v = unsafe { std::ffi::CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) };
    println!("{}", v.to_str().unwrap());
}
