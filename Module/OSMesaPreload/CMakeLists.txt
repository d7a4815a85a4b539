# libZooVolumeOSMesaPreload: linked (or dlopen'ed with RTLD_GLOBAL) before any VTK library, it brings
# libOSMesa into the global symbol scope ahead of the glvnd libraries, and answers
# glXGetProcAddress[ARB] (which Debian's GLX-flavoured GLEW calls) with OSMesaGetProcAddress.
add_library(ZooVolumeOSMesaPreload SHARED zooOSMesaPreload.c)
add_library(ZooVolume::OSMesaPreload ALIAS ZooVolumeOSMesaPreload)
set_target_properties(ZooVolumeOSMesaPreload PROPERTIES
  EXPORT_NAME OSMesaPreload
  VERSION "${PROJECT_VERSION}"
  SOVERSION 1
  C_VISIBILITY_PRESET default)
target_link_libraries(ZooVolumeOSMesaPreload PRIVATE "-Wl,--no-as-needed" "${ZOO_OSMESA_LIBRARY}")
# Never instrumented (ZOO_ENABLE_SANITIZERS, ZOO_ENABLE_FUZZING): zoo-render puts it in
# LD_PRELOAD, which every child inherits (the sanitizers' own symbolizer among them), and a child
# without the sanitizer runtime cannot load an instrumented library.
set_target_properties(ZooVolumeOSMesaPreload PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "")
install(TARGETS ZooVolumeOSMesaPreload EXPORT ZooVolumeOSMesa
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(EXPORT ZooVolumeOSMesa NAMESPACE ZooVolume::
  FILE ZooVolumeOSMesaTargets.cmake
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/ZooVolume")
