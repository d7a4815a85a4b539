# Debian's paraview-dev exports three sets of targets whose files come with python3-paraview: its
# Python modules (the VTKPython and ParaViewPython export sets) and pvpython (ParaViewTools).
# CMake refuses an export set whose files are missing, and python3-paraview cannot be installed
# beside python3-vtk9 (both own vtkmodules), which the VTK 9.1 build needs. The plugin links none
# of these targets (the tests run the programs by path), so when a set's files are absent every
# target of that set is declared here first as an empty imported interface library; the export
# file then finds its targets defined and returns without checking.
function (zoo_declare_missing_paraview_targets config_dir)
  # <prefix>/lib/<arch>/cmake/paraview-5.11: the export files' _IMPORT_PREFIX is <prefix>.
  get_filename_component(prefix "${config_dir}/../../../.." ABSOLUTE)
  foreach (export_file IN ITEMS
      "vtk/VTKPython-targets.cmake" "ParaViewPython-targets.cmake" "ParaViewTools-targets.cmake")
    set(path "${config_dir}/${export_file}")
    if (NOT EXISTS "${path}")
      continue ()
    endif ()
    file(STRINGS "${path}" items_line REGEX "foreach\\(_cmake_expected_target IN ITEMS ")
    string(REGEX REPLACE ".*IN ITEMS ([^)]*)\\).*" "\\1" targets "${items_line}")
    separate_arguments(targets)

    set(missing_file "")
    string(REPLACE ".cmake" "-*.cmake" per_config_pattern "${path}")
    file(GLOB per_config_files "${per_config_pattern}")
    foreach (per_config_file IN LISTS per_config_files)
      file(STRINGS "${per_config_file}" checks REGEX "_cmake_import_check_files_for_")
      foreach (check IN LISTS checks)
        string(REGEX REPLACE ".*\\$\\{_IMPORT_PREFIX\\}/([^\"]*)\".*" "\\1" relative "${check}")
        if (NOT EXISTS "${prefix}/${relative}")
          set(missing_file "${prefix}/${relative}")
          break ()
        endif ()
      endforeach ()
    endforeach ()

    if (missing_file)
      list(LENGTH targets count)
      message(STATUS "ZooVolume: ${export_file} names files of python3-paraview, which is not "
        "installed (${missing_file}); its ${count} targets are declared empty (the plugin uses none)")
      foreach (target IN LISTS targets)
        if (NOT TARGET "${target}")
          add_library("${target}" INTERFACE IMPORTED)
        endif ()
      endforeach ()
    endif ()
  endforeach ()
endfunction ()
