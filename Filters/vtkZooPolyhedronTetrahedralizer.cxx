#include "vtkZooPolyhedronTetrahedralizer.h"

void vtkZooPolyhedronTetrahedralizer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
