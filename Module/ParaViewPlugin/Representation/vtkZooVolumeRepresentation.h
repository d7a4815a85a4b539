/**
 * @class   vtkZooVolumeRepresentation
 * @brief   ParaView's unstructured-grid volume representation with vtkZooProjectedCellMapper,
 *          fed the zoo cells as they are.
 *
 * The "Zoo Volume" representation of the ZooVolume plugin. It is ParaView's
 * vtkUnstructuredGridVolumeRepresentation (colour map, opacity function, unit distance, the
 * stock mappers under SelectMapper) with one more mapper, "Zoo projected cells", the default.
 * While that mapper is active the representation does not run ParaView's
 * vtkVolumeRepresentationPreprocessor, which tetrahedralizes every cell: it merges the blocks of
 * a composite input, removes ghost cells, and hands the grid with its original cell types to
 * vtkPVRenderView (which redistributes it across ranks for ordered compositing, exactly as it
 * does for the stock mappers). The mapper decomposes only the cells that need it. With any other
 * mapper selected the representation behaves exactly like its superclass.
 *
 * The mapper's settings are forwarded: SetProjectionMode, SetSortMode, SetNumberOfThreads
 * (vtkZooProjectedCellMapper's values).
 *
 * @sa vtkZooProjectedCellMapper vtkUnstructuredGridVolumeRepresentation
 */
#ifndef vtkZooVolumeRepresentation_h
#define vtkZooVolumeRepresentation_h

#include "vtkNew.h" // For vtkNew
#include "vtkUnstructuredGridVolumeRepresentation.h"
#include "vtkZooVolumeParaViewModule.h" // For export macro

#include <string> // For std::string

#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_BEGIN
#endif
class vtkExtractBlockUsingDataAssembly;
class vtkUnstructuredGrid;
#if defined(VTK_ABI_NAMESPACE_BEGIN)
VTK_ABI_NAMESPACE_END
#endif
class vtkZooProjectedCellMapper;

class VTKZOOVOLUMEPARAVIEW_EXPORT vtkZooVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkZooVolumeRepresentation* New();
  vtkTypeMacro(vtkZooVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The name under which the mapper is listed in SelectMapper.
  static const char* GetZooMapperName() { return "Zoo projected cells"; }

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /// Forwarded to vtkZooProjectedCellMapper (see its documentation for the values).
  void SetProjectionMode(int mode);
  int GetProjectionMode();
  void SetSortMode(int mode);
  int GetSortMode();
  void SetNumberOfThreads(int threads);
  int GetNumberOfThreads();
  ///@}

  ///@{
  /**
   * Block selection of a composite input (the superclass's, applied here too: these hide the
   * superclass's non-virtual methods of the same names, which ParaView calls by name).
   */
  void SetActiveAssembly(const char* name);
  void AddBlockSelector(const char* selector);
  void RemoveAllBlockSelectors();
  ///@}

  /// The mapper itself (its statistics, its float image).
  vtkZooProjectedCellMapper* GetZooMapper();

  ///@{
  /// Statistics of this process's last render with the zoo mapper (0 before the first).
  vtkIdType GetNumberOfCellsDrawn();
  double GetProjectionSeconds();
  ///@}

protected:
  vtkZooVolumeRepresentation();
  ~vtkZooVolumeRepresentation() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool ZooMapperIsActive();
  // Why the selected scalars cannot be drawn from this process's piece, or empty when they can.
  std::string ScalarProblem();
  static void ForwardMapperWarning(vtkObject*, unsigned long, void*, void* text);

  vtkNew<vtkZooProjectedCellMapper> ZooMapper;
  vtkNew<vtkExtractBlockUsingDataAssembly> BlockExtractor;
  // This process's piece: blocks merged, ghosts removed, zoo cells as they were.
  vtkNew<vtkUnstructuredGrid> ZooPiece;
  std::string ReportedScalarProblem; // said once, until it changes

private:
  vtkZooVolumeRepresentation(const vtkZooVolumeRepresentation&) = delete;
  void operator=(const vtkZooVolumeRepresentation&) = delete;
};

#endif
