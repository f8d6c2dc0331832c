# Robot links and camera sources as Qt plugins arrive with their issues (see DESIGN.md).
