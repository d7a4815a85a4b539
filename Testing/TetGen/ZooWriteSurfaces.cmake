# Writes the input surfaces of the zoo-mesh --surface tests into the current folder: an
# octahedron (closed.vtp), the same with one face missing (open.vtp) and an ASCII STL of the
# octahedron (closed.stl).
set(_points "1 0 0 -1 0 0 0 1 0 0 -1 0 0 0 1 0 0 -1")
set(_closed "0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5")
set(_open "0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5")
function (_zoo_vtp file connectivity count)
  set(_offsets "")
  foreach (_i RANGE 1 ${count})
    math(EXPR _o "${_i} * 3")
    string(APPEND _offsets "${_o} ")
  endforeach ()
  file(WRITE "${file}" "<?xml version=\"1.0\"?>
<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">
  <PolyData>
    <Piece NumberOfPoints=\"6\" NumberOfPolys=\"${count}\">
      <Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">${_points}</DataArray></Points>
      <Polys>
        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">${connectivity}</DataArray>
        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">${_offsets}</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>
")
endfunction ()
_zoo_vtp(closed.vtp "${_closed}" 8)
_zoo_vtp(open.vtp "${_open}" 7)

string(REPLACE " " ";" _p "${_points}")
string(REPLACE " " ";" _c "${_closed}")
set(_stl "solid octahedron\n")
list(LENGTH _c _n)
math(EXPR _last "${_n} - 1")
foreach (_i RANGE 0 ${_last} 3)
  string(APPEND _stl "facet normal 0 0 0\nouter loop\n")
  foreach (_k 0 1 2)
    math(EXPR _j "${_i} + ${_k}")
    list(GET _c ${_j} _v)
    math(EXPR _x "${_v} * 3")
    math(EXPR _y "${_v} * 3 + 1")
    math(EXPR _z "${_v} * 3 + 2")
    list(GET _p ${_x} _px)
    list(GET _p ${_y} _py)
    list(GET _p ${_z} _pz)
    string(APPEND _stl "vertex ${_px} ${_py} ${_pz}\n")
  endforeach ()
  string(APPEND _stl "endloop\nendfacet\n")
endforeach ()
string(APPEND _stl "endsolid octahedron\n")
file(WRITE closed.stl "${_stl}")
