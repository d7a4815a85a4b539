// The camera of --start-azimuth, --elevation, --zoom, --dolly and --parallel, set up on VTK's own
// objects the same way by zoo-render (which renders with it) and zoo-reference (which reads its
// matrices back), so that their images compare pixel for pixel.
#ifndef zooProgramCamera_h
#define zooProgramCamera_h

struct ZooRenderOptions;
class vtkRenderer;

namespace zoo
{
// Resets the active camera of `renderer` to `bounds` and turns, tilts, zooms and dollies it.
void SetUpCamera(vtkRenderer* renderer, const ZooRenderOptions& options, const double bounds[6]);
}

#endif
