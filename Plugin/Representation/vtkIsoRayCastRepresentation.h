/**
 * @class   vtkIsoRayCastRepresentation
 * @brief   ParaView's image volume representation drawn by vtkIsoRayCastMapper
 *
 * The volume representation of ParaView (colour map, shading, iso-values of the volume
 * property) with the CPU iso-surface ray caster as its mapper, always in iso-surface blend
 * mode, plus the mapper's own settings.
 */
#ifndef vtkIsoRayCastRepresentation_h
#define vtkIsoRayCastRepresentation_h

#include "IsoKDParaViewModule.h"
#include "vtkImageVolumeRepresentation.h"

class ISOKDPARAVIEW_EXPORT vtkIsoRayCastRepresentation : public vtkImageVolumeRepresentation
{
public:
  static vtkIsoRayCastRepresentation* New();
  vtkTypeMacro(vtkIsoRayCastRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Forwarded to vtkIsoRayCastMapper.
   */
  vtkSetMacro(IntersectionMethod, int);
  vtkGetMacro(IntersectionMethod, int);
  vtkSetMacro(Acceleration, int);
  vtkGetMacro(Acceleration, int);
  vtkSetMacro(LeafSize, int);
  vtkGetMacro(LeafSize, int);
  vtkSetMacro(GridCellSize, int);
  vtkGetMacro(GridCellSize, int);
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  vtkSetMacro(ImageSampleDistance, int);
  vtkGetMacro(ImageSampleDistance, int);
  vtkSetMacro(Shadows, bool);
  vtkGetMacro(Shadows, bool);
  vtkSetMacro(AmbientOcclusionSamples, int);
  vtkGetMacro(AmbientOcclusionSamples, int);
  vtkSetMacro(AmbientOcclusionRadius, double);
  vtkGetMacro(AmbientOcclusionRadius, double);
  ///@}

protected:
  vtkIsoRayCastRepresentation();
  ~vtkIsoRayCastRepresentation() override;

  void UpdateMapperParameters() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  // The mapper's defaults (taken from a new mapper).
  int IntersectionMethod;
  int Acceleration;
  int LeafSize;
  int GridCellSize;
  int NumberOfThreads;
  int ImageSampleDistance;
  bool Shadows;
  int AmbientOcclusionSamples;
  double AmbientOcclusionRadius;

private:
  vtkIsoRayCastRepresentation(const vtkIsoRayCastRepresentation&) = delete;
  void operator=(const vtkIsoRayCastRepresentation&) = delete;
};

#endif
