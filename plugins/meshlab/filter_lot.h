// The MeshLab 2020.09 filter "Surface Reconstruction: Local Optimum Triangulation": a thin shell
// over lot's C ABI (lot.hpp). It triangulates the current layer's vertices and writes the
// triangles into that layer (vertex order, colours, normals and quality untouched) or into a
// new layer. Every lot parameter is a filter parameter with lot's default.
//
// Built against the headers of MeshLab 2020.09 (MeshFilterInterface, src/common/interfaces.h)
// with MESHLAB_SCALAR=float, like Debian's meshlab package. See README.md for the port to
// MeshLab 2022+ (FilterPlugin).

#ifndef LOT_MESHLAB_FILTER_LOT_H
#define LOT_MESHLAB_FILTER_LOT_H

#include <common/interfaces.h>

#include <QObject>

class FilterLotPlugin : public QObject, public MeshFilterInterface {
    Q_OBJECT
    MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
    Q_INTERFACES(MeshFilterInterface)

public:
    enum { FP_LOT };

    FilterLotPlugin();

    QString pluginName() const override;
    QString filterName(FilterIDType filter) const override;
    QString filterInfo(FilterIDType filter) const override;
    FilterClass getClass(QAction *action) override;
    FILTER_ARITY filterArity(QAction *action) const override;
    int getPreConditions(QAction *action) const override;
    int postCondition(QAction *action) const override;
    void initParameterSet(QAction *action, MeshModel &m, RichParameterList &parameters) override;
    bool applyFilter(QAction *action, MeshDocument &md, const RichParameterList &parameters,
                     vcg::CallBackPos *cb) override;

private:
    bool triangulate(MeshDocument &md, const RichParameterList &parameters, vcg::CallBackPos *cb);
    bool fail(const QString &message);
};

#endif
