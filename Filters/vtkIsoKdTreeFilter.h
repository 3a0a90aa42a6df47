/**
 * @class   vtkIsoKdTreeFilter
 * @brief   builds a min/max kD-tree over the point scalars of a vtkImageData
 *
 * The output is the input image (shallow copy) with the tree attached as field data
 * (IsoKD.KdTree.*, see vtkIsoKdTreeFieldData.h), so it survives shallow copies, pass-through
 * filters, .vti files written in binary mode and ParaView's client-server transfer.
 * vtkIsoRayCastMapper uses an attached tree instead of building its own.
 *
 * The midpoint tree (the implicit kD-tree of Wald et al. 2005) serves every iso-value equally;
 * the SAH and hybrid trees (Schilling 2009) tune their splits to IsoValue but still render
 * every iso-value exactly. The scalars are chosen with SetInputArrayToProcess (default: the
 * active point scalars) and, for multi-component arrays, Component. The tree is rebuilt only
 * when the input or a property changes.
 */
#ifndef vtkIsoKdTreeFilter_h
#define vtkIsoKdTreeFilter_h

#include "IsoKDFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

class ISOKDFILTERS_EXPORT vtkIsoKdTreeFilter : public vtkImageAlgorithm
{
public:
  static vtkIsoKdTreeFilter* New();
  vtkTypeMacro(vtkIsoKdTreeFilter, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SplitMethods
  {
    MIDPOINT = 0,
    SURFACE_AREA_HEURISTIC = 1,
    HYBRID = 2
  };

  ///@{
  /**
   * Where nodes split: MIDPOINT (default), SURFACE_AREA_HEURISTIC or HYBRID.
   */
  vtkSetClampMacro(SplitMethod, int, MIDPOINT, HYBRID);
  vtkGetMacro(SplitMethod, int);
  void SetSplitMethodToMidpoint() { this->SetSplitMethod(MIDPOINT); }
  void SetSplitMethodToSurfaceAreaHeuristic() { this->SetSplitMethod(SURFACE_AREA_HEURISTIC); }
  void SetSplitMethodToHybrid() { this->SetSplitMethod(HYBRID); }
  ///@}

  ///@{
  /**
   * A node becomes a leaf once no extent exceeds this many cells (default 8, Core's).
   */
  vtkSetClampMacro(LeafSize, int, 1, VTK_INT_MAX);
  vtkGetMacro(LeafSize, int);
  ///@}

  ///@{
  /**
   * The iso-value the SAH and hybrid splits are tuned to (default 0).
   */
  vtkSetMacro(IsoValue, double);
  vtkGetMacro(IsoValue, double);
  ///@}

  ///@{
  /**
   * The SAH cost formula of Schilling 2009: 0 (a), 1 (b) or 2 (c, the default).
   */
  vtkSetClampMacro(SahCostFormula, int, 0, 2);
  vtkGetMacro(SahCostFormula, int);
  ///@}

  ///@{
  /**
   * Hybrid tree: nodes whose fraction of iso cells reaches this continue with midpoint
   * splits (default 0.5).
   */
  vtkSetClampMacro(HybridRatio, double, 0.0, 1.0);
  vtkGetMacro(HybridRatio, double);
  ///@}

  ///@{
  /**
   * Component of a multi-component array to build for (default 0).
   */
  vtkSetClampMacro(Component, int, 0, VTK_INT_MAX);
  vtkGetMacro(Component, int);
  ///@}

  ///@{
  /**
   * OpenMP threads for the build; 0 (default) uses all.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Statistics of the last build (valid after Update()).
   */
  vtkGetMacro(NumberOfNodes, vtkIdType);
  vtkGetMacro(MaximumDepth, int);
  vtkGetMacro(TreeBytes, vtkIdType);
  vtkGetMacro(SummedAreaTableBytes, vtkIdType);
  vtkGetMacro(BuildSeconds, double);
  /** How many times RequestData built a tree (it does not when nothing changed). */
  vtkGetMacro(NumberOfBuilds, int);
  ///@}

protected:
  vtkIsoKdTreeFilter();
  ~vtkIsoKdTreeFilter() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int SplitMethod = MIDPOINT;
  int LeafSize;
  double IsoValue = 0.0;
  int SahCostFormula = 2;
  double HybridRatio = 0.5;
  int Component = 0;
  int NumberOfThreads = 0;

  vtkIdType NumberOfNodes = 0;
  int MaximumDepth = 0;
  vtkIdType TreeBytes = 0;
  vtkIdType SummedAreaTableBytes = 0;
  double BuildSeconds = 0.0;
  int NumberOfBuilds = 0;

private:
  vtkIsoKdTreeFilter(const vtkIsoKdTreeFilter&) = delete;
  void operator=(const vtkIsoKdTreeFilter&) = delete;
};

#endif
