# zoovolume_link_osmesa_first(<target>)
#
# Makes <target> (an executable) headless-capable: libZooVolumeOSMesaPreload and libOSMesa become
# its first DT_NEEDED entries, so their symbols win over the glvnd libraries that VTK pulls in.
# Link order alone decides this, so the options go before the objects on the link line.
function (zoovolume_link_osmesa_first target)
  if (TARGET ZooVolumeOSMesaPreload)
    set(_zoo_preload ZooVolumeOSMesaPreload)
  else ()
    set(_zoo_preload ZooVolume::OSMesaPreload)
  endif ()
  if (NOT ZOO_OSMESA_LIBRARY)
    find_library(ZOO_OSMESA_LIBRARY NAMES OSMesa REQUIRED)
  endif ()
  target_link_options("${target}" BEFORE PRIVATE
    "LINKER:--no-as-needed" "$<TARGET_FILE:${_zoo_preload}>" "${ZOO_OSMESA_LIBRARY}")
  if (TARGET ZooVolumeOSMesaPreload)
    add_dependencies("${target}" ZooVolumeOSMesaPreload)
  endif ()
endfunction ()
