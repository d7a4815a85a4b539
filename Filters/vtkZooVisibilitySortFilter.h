/**
 * @class   vtkZooVisibilitySortFilter
 * @brief   Outputs the input mesh with its visibility order for a camera.
 *
 * A pipeline filter around vtkZooVisibilitySort, as vtkDepthSortPolyData is one for polygons: the
 * output is the input (a shallow copy: the cells are not copied) with the field-data
 * vtkIdTypeArray "VisibilityOrder" holding every cell id once, back to front (or front to back,
 * SetDirection) for the camera of SetCamera, and single-value vtkIdTypeArrays
 * "NumberOfCellsInCycles" and "NumberOfCyclesBroken". The sort (and its view-independent
 * adjacency, kept while the input does not change) lives inside the filter; GetMTime folds in the
 * camera's MTime, so moving the camera re-executes the filter. Without a camera the filter reports
 * an error and outputs the mesh without an order.
 *
 * @sa vtkZooVisibilitySort vtkDepthSortPolyData
 */
#ifndef vtkZooVisibilitySortFilter_h
#define vtkZooVisibilitySortFilter_h

#include "vtkSmartPointer.h" // For vtkSmartPointer
#include "vtkUnstructuredGridAlgorithm.h"
#include "vtkZooVolumeFiltersModule.h" // For export macro

class vtkCamera;
class vtkMatrix4x4;
class vtkZooVisibilitySort;

class VTKZOOVOLUMEFILTERS_EXPORT vtkZooVisibilitySortFilter : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkZooVisibilitySortFilter* New();
  vtkTypeMacro(vtkZooVisibilitySortFilter, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The camera to sort for (required).
   */
  virtual void SetCamera(vtkCamera* camera);
  vtkGetObjectMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /**
   * The matrix taking the mesh to world coordinates (the volume's matrix); none: identity.
   */
  virtual void SetModelTransform(vtkMatrix4x4* matrix);
  vtkGetObjectMacro(ModelTransform, vtkMatrix4x4);
  ///@}

  ///@{
  /**
   * Passed to the sort: vtkZooVisibilitySort::SortModes (default Auto), the render resolution
   * SXMPVO needs, and the direction (vtkVisibilitySort::BACK_TO_FRONT, the default, or
   * FRONT_TO_BACK).
   */
  vtkSetClampMacro(SortMode, int, 0, 2);
  vtkGetMacro(SortMode, int);
  vtkSetVector2Macro(ViewportSize, int);
  vtkGetVector2Macro(ViewportSize, int);
  vtkSetClampMacro(Direction, int, 0, 1);
  vtkGetMacro(Direction, int);
  ///@}

  /**
   * The sort used inside (for its statistics).
   */
  vtkZooVisibilitySort* GetSort();

  /**
   * Includes the camera's and the model transform's MTime.
   */
  vtkMTimeType GetMTime() override;

protected:
  vtkZooVisibilitySortFilter();
  ~vtkZooVisibilitySortFilter() override;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  void ReportReferences(vtkGarbageCollector* collector) override;

  vtkCamera* Camera = nullptr;
  vtkMatrix4x4* ModelTransform = nullptr;
  int SortMode = 2;
  int ViewportSize[2] = { 0, 0 };
  int Direction = 0;
  vtkSmartPointer<vtkZooVisibilitySort> Sort;

private:
  vtkZooVisibilitySortFilter(const vtkZooVisibilitySortFilter&) = delete;
  void operator=(const vtkZooVisibilitySortFilter&) = delete;
};

#endif
