#include "vtkZooVolumeRepresentation.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkExtractBlockUsingDataAssembly.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkInformationRequestKey.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMergeBlocks.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPVGeometryFilter.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPolyDataMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkZooProjectedCellMapper.h"

#include <cstring>

vtkStandardNewMacro(vtkZooVolumeRepresentation);

//------------------------------------------------------------------------------
vtkZooVolumeRepresentation::vtkZooVolumeRepresentation()
{
  // A process whose piece is empty after redistribution is normal in parallel: it draws nothing
  // and still takes part in the compositing. The mapper's "no cells" warning is dropped here
  // (its other warnings and errors reach the output window as usual).
  vtkNew<vtkCallbackCommand> warnings;
  warnings->SetCallback(&vtkZooVolumeRepresentation::ForwardMapperWarning);
  this->ZooMapper->AddObserver(vtkCommand::WarningEvent, warnings);
  this->AddVolumeMapper(GetZooMapperName(), this->ZooMapper);
  this->SetActiveVolumeMapper(GetZooMapperName());
}

//------------------------------------------------------------------------------
vtkZooVolumeRepresentation::~vtkZooVolumeRepresentation() = default;

//------------------------------------------------------------------------------
void vtkZooVolumeRepresentation::ForwardMapperWarning(vtkObject*, unsigned long, void*, void* text)
{
  const char* message = static_cast<const char*>(text);
  if (message && !std::strstr(message, vtkZooProjectedCellMapper::GetNoCellsWarning()))
  {
    vtkOutputWindowDisplayWarningText(message);
  }
}

//------------------------------------------------------------------------------
bool vtkZooVolumeRepresentation::ZooMapperIsActive()
{
  return this->GetActiveVolumeMapper() == this->ZooMapper.GetPointer();
}

//------------------------------------------------------------------------------
void vtkZooVolumeRepresentation::SetActiveAssembly(const char* name)
{
  this->BlockExtractor->SetAssemblyName(name);
  this->Superclass::SetActiveAssembly(name);
}

void vtkZooVolumeRepresentation::AddBlockSelector(const char* selector)
{
  this->BlockExtractor->AddSelector(selector);
  this->Superclass::AddBlockSelector(selector);
}

void vtkZooVolumeRepresentation::RemoveAllBlockSelectors()
{
  this->BlockExtractor->ClearSelectors();
  this->Superclass::RemoveAllBlockSelectors();
}

//------------------------------------------------------------------------------
int vtkZooVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->ZooMapperIsActive())
  {
    this->ZooPiece->Initialize();
    return this->Superclass::RequestData(request, inputVector, outputVector);
  }

  // What the superclass's vtkVolumeRepresentationPreprocessor does, less the tetrahedralization:
  // the selected blocks merged into one grid (points not merged), ghost cells removed.
  vtkMath::UninitializeBounds(this->DataBounds);
  auto piece = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkAlgorithmOutput* port = this->GetInternalOutputPort();
    port->GetProducer()->Update(port->GetIndex());
    vtkDataObject* input = port->GetProducer()->GetOutputDataObject(port->GetIndex());
    if (auto grid = vtkUnstructuredGrid::SafeDownCast(input))
    {
      piece->ShallowCopy(grid);
    }
    else if (input)
    {
      vtkNew<vtkMergeBlocks> merger;
      merger->MergePointsOff();
      if (vtkCompositeDataSet::SafeDownCast(input))
      {
        this->BlockExtractor->SetInputData(input);
        merger->SetInputConnection(this->BlockExtractor->GetOutputPort());
      }
      else
      {
        merger->SetInputData(input);
      }
      merger->Update();
      this->BlockExtractor->SetInputData(nullptr);
      if (auto merged = vtkUnstructuredGrid::SafeDownCast(merger->GetOutputDataObject(0)))
      {
        piece->ShallowCopy(merged);
      }
    }
    piece->RemoveGhostCells();
    if (piece->GetNumberOfCells() > 0)
    {
      piece->GetBounds(this->DataBounds);
    }
    if (this->UseSeparateOpacityArray)
    {
      vtkErrorMacro("Zoo Volume: a separate opacity array is not supported by the "
        << GetZooMapperName() << " mapper; the first array's own opacity function is used");
    }
  }
  this->ZooPiece->ShallowCopy(piece);
  // The superclass's RequestData would run the tetrahedralizing preprocessor; its base does the
  // rest (bookkeeping of vtkPVDataRepresentation).
  return this->vtkVolumeRepresentation::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkZooVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  // Decided on the active mapper alone: the first REQUEST_UPDATE comes before the first
  // RequestData (it runs inside the base class's handling), and the view keeps the first piece it
  // is given until the pipeline re-executes.
  if (!this->ZooMapperIsActive())
  {
    return this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo);
  }
  if (!this->vtkVolumeRepresentation::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }

  // The superclass's requests with our piece in place of the preprocessor's output: the view
  // redistributes it across ranks (kd-tree, boundary cells assigned once) so that the ranks'
  // images composite in visibility order.
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
    vtkPVRenderView::SetPiece(inInfo, this, this->ZooPiece);
    if (this->UseDataPartitions)
    {
      vtkPVRenderView::SetOrderedCompositingConfiguration(
        inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION);
    }
    else
    {
      vtkPVRenderView::SetOrderedCompositingConfiguration(inInfo, this,
        vtkPVRenderView::DATA_IS_REDISTRIBUTABLE | vtkPVRenderView::USE_DATA_FOR_LOAD_BALANCING);
    }
    vtkPVRenderView::SetRedistributionModeToUniquelyAssignBoundaryCells(inInfo, this);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);

    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    this->Actor->SetMapper(nullptr);
  }
  else if (request_type == vtkPVView::REQUEST_UPDATE_LOD())
  {
    this->LODGeometryFilter->SetInputData(vtkPVView::GetPiece(inInfo, this));
    this->LODGeometryFilter->SetUseOutline(
      inInfo->Has(vtkPVRenderView::USE_OUTLINE_FOR_LOD()) ? 1 : 0);
    this->LODGeometryFilter->Update();
    vtkPVRenderView::SetPieceLOD(inInfo, this, this->LODGeometryFilter->GetOutputDataObject(0));
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    this->UpdateMapperParameters();
    const std::string problem = this->ScalarProblem();
    if (problem != this->ReportedScalarProblem && !problem.empty())
    {
      vtkWarningMacro(<< "Zoo Volume: " << problem << "; nothing is drawn");
    }
    this->ReportedScalarProblem = problem;
    this->Actor->SetEnableLOD(inInfo->Has(vtkPVRenderView::USE_LOD()) ? 1 : 0);

    vtkAlgorithmOutput* producerPort = vtkPVRenderView::GetPieceProducer(inInfo, this);
    vtkAlgorithmOutput* producerPortLOD = vtkPVRenderView::GetPieceProducerLOD(inInfo, this);
    if (problem.empty() && producerPort &&
      vtkUnstructuredGrid::SafeDownCast(producerPort->GetProducer()->GetOutputDataObject(0)))
    {
      this->ZooMapper->SetInputConnection(producerPort);
    }
    else
    {
      this->Actor->SetMapper(nullptr);
    }
    this->LODMapper->SetInputConnection(producerPortLOD);
  }
  return 1;
}

//------------------------------------------------------------------------------
std::string vtkZooVolumeRepresentation::ScalarProblem()
{
  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* name = info && info->Has(vtkDataObject::FIELD_NAME())
    ? info->Get(vtkDataObject::FIELD_NAME())
    : nullptr;
  if (!name || !*name)
  {
    return "no array is selected to colour by (choose a point or cell array)";
  }
  if (this->ZooPiece->GetNumberOfCells() == 0)
  {
    return std::string(); // an empty piece is not a problem (see the constructor)
  }
  const bool onCells = info->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
    info->Get(vtkDataObject::FIELD_ASSOCIATION()) == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  vtkDataSetAttributes* attributes = onCells
    ? static_cast<vtkDataSetAttributes*>(this->ZooPiece->GetCellData())
    : static_cast<vtkDataSetAttributes*>(this->ZooPiece->GetPointData());
  if (!attributes->GetAbstractArray(name))
  {
    return std::string("the ") + (onCells ? "cell" : "point") + " array \"" + name +
      "\" is missing from the merged grid (blocks are merged keeping only the arrays that every "
      "block has)";
  }
  return std::string();
}

//------------------------------------------------------------------------------
void vtkZooVolumeRepresentation::SetProjectionMode(int mode)
{
  this->ZooMapper->SetProjectionMode(mode);
}

int vtkZooVolumeRepresentation::GetProjectionMode()
{
  return this->ZooMapper->GetProjectionMode();
}

void vtkZooVolumeRepresentation::SetSortMode(int mode)
{
  this->ZooMapper->SetSortMode(mode);
}

int vtkZooVolumeRepresentation::GetSortMode()
{
  return this->ZooMapper->GetSortMode();
}

void vtkZooVolumeRepresentation::SetNumberOfThreads(int threads)
{
  this->ZooMapper->SetNumberOfThreads(threads);
}

int vtkZooVolumeRepresentation::GetNumberOfThreads()
{
  return this->ZooMapper->GetNumberOfThreads();
}

vtkZooProjectedCellMapper* vtkZooVolumeRepresentation::GetZooMapper()
{
  return this->ZooMapper;
}

vtkIdType vtkZooVolumeRepresentation::GetNumberOfCellsDrawn()
{
  return this->ZooMapper->GetNumberOfCellsDrawn();
}

double vtkZooVolumeRepresentation::GetProjectionSeconds()
{
  return this->ZooMapper->GetProjectionSeconds();
}

//------------------------------------------------------------------------------
void vtkZooVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ZooMapperActive: " << (this->ZooMapperIsActive() ? "yes" : "no") << "\n";
  os << indent << "ZooPiece cells: " << this->ZooPiece->GetNumberOfCells() << "\n";
  os << indent << "ZooMapper:\n";
  this->ZooMapper->PrintSelf(os, indent.GetNextIndent());
}
