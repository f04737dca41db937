<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>lot</name>
  <description>Local optimum triangulation: turns a point cloud (a Points feature) into a mesh whose vertices are the points, without normals or a radius.</description>
  <version>0.1.0</version>
  <date>2026-12-12</date>
  <maintainer>lot developers</maintainer>
  <license>MIT OR Apache-2.0</license>
  <icon>lot.svg</icon>
  <content>
    <workbench>
      <name>lot</name>
      <classname>LotWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>lot.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <tag>mesh</tag>
      <tag>point cloud</tag>
      <tag>reverse engineering</tag>
    </workbench>
  </content>
</package>
