"""What every layer agrees on, importing no other part of multibot: task codes and plans,
errors, the competency library, the landmark library, the language backends' seam.

Modules
    tasks        Task, Plan: the task codes of shared/CONTRACT.md
    errors       MultibotError and its kinds; the one refusal shape
    competency   the Robotics Competency Library (data/competency.yaml), pydantic-validated
    landmarks    the shared landmark library (digit signs found by the robots)
    language     Message, LLMBackend and the language backends' registry by name
    angles       wrap_angle
"""
