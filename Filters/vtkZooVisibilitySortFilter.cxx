#include "vtkZooVisibilitySortFilter.h"

#include "vtkZooVisibilitySort.h"

#include "vtkCamera.h"
#include "vtkFieldData.h"
#include "vtkGarbageCollector.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>

vtkStandardNewMacro(vtkZooVisibilitySortFilter);
vtkCxxSetObjectMacro(vtkZooVisibilitySortFilter, Camera, vtkCamera);
vtkCxxSetObjectMacro(vtkZooVisibilitySortFilter, ModelTransform, vtkMatrix4x4);

vtkZooVisibilitySortFilter::vtkZooVisibilitySortFilter()
  : Sort(vtkSmartPointer<vtkZooVisibilitySort>::New())
{
}

vtkZooVisibilitySortFilter::~vtkZooVisibilitySortFilter()
{
  this->SetCamera(nullptr);
  this->SetModelTransform(nullptr);
  this->Sort->SetInput(nullptr);
}

vtkZooVisibilitySort* vtkZooVisibilitySortFilter::GetSort()
{
  return this->Sort;
}

vtkMTimeType vtkZooVisibilitySortFilter::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Camera)
  {
    t = std::max(t, this->Camera->GetMTime());
  }
  if (this->ModelTransform)
  {
    t = std::max(t, this->ModelTransform->GetMTime());
  }
  return t;
}

void vtkZooVisibilitySortFilter::ReportReferences(vtkGarbageCollector* collector)
{
  this->Superclass::ReportReferences(collector);
  vtkGarbageCollectorReport(collector, this->Camera, "Camera");
}

int vtkZooVisibilitySortFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!input || !output)
  {
    return 0;
  }
  output->ShallowCopy(input);
  if (!this->Camera)
  {
    vtkErrorMacro("no camera: set one with SetCamera");
    this->Sort->SetInput(nullptr);
    return 1;
  }
  vtkZooVisibilitySort* sort = this->Sort;
  sort->SetInput(input); // the adjacency is kept while the input does not change
  sort->SetCamera(this->Camera);
  vtkNew<vtkMatrix4x4> identity;
  sort->SetModelTransform(this->ModelTransform ? this->ModelTransform : identity.Get());
  sort->SetSortMode(this->SortMode);
  sort->SetViewportSize(this->ViewportSize);
  sort->SetDirection(this->Direction);
  sort->SetMaxCellsReturned(1 << 20);

  vtkNew<vtkIdTypeArray> order;
  order->SetName("VisibilityOrder");
  order->Allocate(input->GetNumberOfCells());
  sort->InitTraversal();
  while (vtkIdTypeArray* block = sort->GetNextCells())
  {
    for (vtkIdType i = 0; i < block->GetNumberOfTuples(); ++i)
    {
      order->InsertNextValue(block->GetValue(i));
    }
  }
  vtkNew<vtkFieldData> fields;
  fields->ShallowCopy(input->GetFieldData());
  fields->AddArray(order);
  auto stat = [&fields](const char* name, vtkIdType value) {
    vtkNew<vtkIdTypeArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fields->AddArray(a);
  };
  stat("NumberOfCellsInCycles", sort->GetNumberOfCellsInCycles());
  stat("NumberOfCyclesBroken", sort->GetNumberOfCyclesBroken());
  output->SetFieldData(fields);
  return 1;
}

void vtkZooVisibilitySortFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Camera: " << this->Camera << "\n";
  os << indent << "ModelTransform: " << this->ModelTransform << "\n";
  os << indent << "SortMode: " << this->SortMode << "\n";
  os << indent << "ViewportSize: " << this->ViewportSize[0] << " x " << this->ViewportSize[1]
     << "\n";
  os << indent << "Direction: " << this->Direction << "\n";
}
